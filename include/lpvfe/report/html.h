#pragma once
// Pieces of the self-contained HTML reports (`lpvfe reproduce`, `lpvfe report`): escaping, images embedded
// as base64 data URIs (the page works when its directory is copied, or on its own), number formatting and
// table cells whose number is read from a JSON summary and says where from.
//
// A JSON-sourced cell is <td class="num" data-src="FILE#POINTER">TEXT</td>: FILE is the summary's name in the
// report directory, POINTER an RFC 6901 JSON pointer into it, TEXT formatNumber of the value there. Tests (and
// readers) can check every such number against its source.
#include <string>
#include <string_view>

#include "lpvfe/io/json.h"

namespace lpvfe::report {

// &, <, >, " and ' escaped: safe in element text and in quoted attribute values.
std::string escapeHtml(std::string_view text);

// RFC 4648 base64 with padding.
std::string base64Encode(std::string_view bytes);

// "data:<mime>;base64,..." of the file's bytes; std::runtime_error naming the file if it cannot be read.
std::string dataUri(const std::string& path, const std::string& mime);

// `significant` significant digits, no trailing zeros, "-" for NaN/infinity; integers below 1e15 in full.
std::string formatNumber(double value, int significant = 4);

// The text a JSON value is shown as: numbers by formatNumber, null as "-", booleans "yes"/"no", strings as
// they are (escaped by the caller's cell function).
std::string formatJsonValue(const io::Json& value, int significant = 4);

// A <td> for the value at `pointer` in `summary` (read from the report directory's `file`), with data-src;
// the value missing from the summary gives <td class="missing">n/a</td> (no data-src).
std::string jsonCell(const io::Json& summary, const std::string& file, const std::string& pointer, int significant = 4);

// <figure> with the PNG at `png_path` embedded, `alt` (escaped), links to <stem>.png/.svg/.csv/.gp (`stem`
// relative to the page) and `caption_html` (HTML, as is).
std::string figureBlock(const std::string& png_path, const std::string& stem, const std::string& alt,
                        const std::string& caption_html);

// A complete page: doctype, UTF-8, the report style sheet, `title` (escaped) and `body` (HTML, as is).
std::string htmlPage(const std::string& title, const std::string& body);

}  // namespace lpvfe::report
