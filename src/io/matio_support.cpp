#include "matio_support.h"

#include <mutex>

namespace lpvfe::io::detail {
namespace {

thread_local std::string matio_last_message;
void captureMatioLog(int /*level*/, char* message) { matio_last_message = message != nullptr ? message : ""; }

}  // namespace

void installMatioLog() {
  static std::once_flag once;
  std::call_once(once, [] { Mat_LogInitFunc("lpvfe", &captureMatioLog); });
  matio_last_message.clear();
}

std::string matioDetail() { return matio_last_message.empty() ? "" : " (matio: " + matio_last_message + ")"; }

std::string matClassName(matio_classes class_type) {
  switch (class_type) {
    case MAT_C_CELL: return "a cell array";
    case MAT_C_STRUCT: return "a struct";
    case MAT_C_OBJECT: return "an object";
    case MAT_C_CHAR: return "a char array";
    case MAT_C_SPARSE: return "a sparse matrix";
    case MAT_C_SINGLE: return "single precision";
    case MAT_C_INT8: case MAT_C_UINT8: case MAT_C_INT16: case MAT_C_UINT16:
    case MAT_C_INT32: case MAT_C_UINT32: case MAT_C_INT64: case MAT_C_UINT64: return "an integer array";
    case MAT_C_FUNCTION: return "a function handle";
    case MAT_C_OPAQUE: return "an opaque object";
    default: return "not a double array";
  }
}

}  // namespace lpvfe::io::detail
