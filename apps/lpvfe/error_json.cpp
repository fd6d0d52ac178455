#include "error_json.h"

#include <filesystem>
#include <regex>

namespace lpvfe::cli {

io::Json errorJson(const std::string& message) {
  io::Json file = nullptr, key = nullptr;
  // The leading path: the longest prefix before a ": " that exists on disk ("cannot write 'P'" names P).
  std::smatch match;
  if (std::regex_search(message, match, std::regex("^cannot write '([^']+)'"))) {
    file = match[1].str();
  } else {
    for (std::size_t colon = message.find(": "); colon != std::string::npos; colon = message.find(": ", colon + 1)) {
      std::error_code error;
      if (std::filesystem::exists(message.substr(0, colon), error)) file = message.substr(0, colon);
    }
  }
  if (std::regex_search(message, match, std::regex("(?:key|column) '([^']+)'"))) key = match[1].str();
  return {{"error", {{"message", message}, {"file", file}, {"key", key}}}};
}

}  // namespace lpvfe::cli
