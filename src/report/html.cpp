#include "lpvfe/report/html.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace lpvfe::report {

std::string escapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base64Encode(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += '=';
  }
  return out;
}

std::string dataUri(const std::string& path, const std::string& mime) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path + " to embed it in the report");
  std::stringstream bytes;
  bytes << in.rdbuf();
  return "data:" + mime + ";base64," + base64Encode(bytes.str());
}

std::string formatNumber(double value, int significant) {
  if (!std::isfinite(value)) return "-";
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.0f", value + 0.0);  // + 0.0: no "-0"
    return buffer;
  }
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", significant, value);
  return buffer;
}

std::string formatJsonValue(const io::Json& value, int significant) {
  if (value.is_null()) return "-";
  if (value.is_boolean()) return value.get<bool>() ? "yes" : "no";
  if (value.is_number()) return formatNumber(value.get<double>(), significant);
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

std::string jsonCell(const io::Json& summary, const std::string& file, const std::string& pointer, int significant) {
  const io::Json::json_pointer where(pointer);
  if (!summary.contains(where)) return "<td class=\"missing\">n/a</td>";
  const io::Json& value = summary.at(where);
  const char* kind = value.is_number() || value.is_null() ? "num" : "txt";
  return std::string("<td class=\"") + kind + "\" data-src=\"" + escapeHtml(file + "#" + pointer) + "\">" +
         escapeHtml(formatJsonValue(value, significant)) + "</td>";
}

std::string figureBlock(const std::string& png_path, const std::string& stem, const std::string& alt,
                        const std::string& caption_html) {
  const std::string link = escapeHtml(stem);
  return "<figure>\n<img src=\"" + dataUri(png_path, "image/png") + "\" alt=\"" + escapeHtml(alt) + "\">\n<figcaption>" +
         caption_html + "<div class=\"files\">Files: <a href=\"" + link + ".png\">PNG</a> · <a href=\"" + link +
         ".svg\">SVG</a> · <a href=\"" + link + ".csv\">data (CSV)</a> · <a href=\"" + link +
         ".gp\">gnuplot script</a></div></figcaption>\n</figure>\n";
}

std::string htmlPage(const std::string& title, const std::string& body) {
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" << escapeHtml(title)
       << "</title>\n<style>\n"
       << "body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;max-width:1250px;margin:2em auto;"
          "padding:0 1em;color:#222;line-height:1.45}\n"
       << "h1{font-size:1.6em}h2{font-size:1.3em;border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\n"
       << "h3{font-size:1.05em}\n"
       << "figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}\n"
       << "figcaption{font-size:.95em;color:#333}.paper{font-style:italic}\n"
       << "table{border-collapse:collapse;margin:.6em 0;font-size:.92em}"
          "th,td{border:1px solid #ccc;padding:.25em .6em;text-align:left}"
          "td.num{text-align:right;font-variant-numeric:tabular-nums}th{background:#f3f3f3}\n"
       << "code,pre{background:#f6f6f6;font-size:.9em}pre{padding:.6em;overflow-x:auto;white-space:pre-wrap}\n"
       << ".note{background:#fff8e1;border-left:4px solid #e6a800;padding:.4em .8em}\n"
       << ".diff{background:#eef5fb;border-left:4px solid #0072B2;padding:.4em .8em}\n"
       << ".files{font-size:.88em;color:#555}\n"
       << "</style>\n</head>\n<body>\n"
       << body << "\n</body>\n</html>\n";
  return page.str();
}

}  // namespace lpvfe::report
