#pragma once
// What the MAT reader and writer share about matio (src/io only): its log routed into our messages, and
// the names of the classes a log variable must not be.
#include <matio.h>

#include <memory>
#include <string>

namespace lpvfe::io::detail {

// matio reports through a global log function (stderr by default). installMatioLog() routes its messages
// into a thread-local buffer (and clears it); matioDetail() is " (matio: <last message>)" or "".
void installMatioLog();
std::string matioDetail();

// "a cell array", "an integer array", ...: what a variable is when it is not a real double vector.
std::string matClassName(matio_classes class_type);

struct MatCloser {
  void operator()(mat_t* file) const { Mat_Close(file); }
};
struct MatVarFreer {
  void operator()(matvar_t* variable) const { Mat_VarFree(variable); }
};
using MatFile = std::unique_ptr<mat_t, MatCloser>;
using MatVariable = std::unique_ptr<matvar_t, MatVarFreer>;

}  // namespace lpvfe::io::detail
