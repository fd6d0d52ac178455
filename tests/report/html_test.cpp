// report/html.h: escaping, base64 (RFC 4648 test vectors), number cells that name their source.
#include "lpvfe/report/html.h"

#include <gtest/gtest.h>

#include <cmath>

#include "report/report_test_support.h"

namespace lpvfe::testing {
namespace {

TEST(Html, EscapesMarkupAndQuotes) {
  EXPECT_EQ(report::escapeHtml("<a href=\"x\">Tom & Jerry's</a>"),
            "&lt;a href=&quot;x&quot;&gt;Tom &amp; Jerry&#39;s&lt;/a&gt;");
  EXPECT_EQ(report::escapeHtml("plain"), "plain");
}

TEST(Html, Base64FollowsRfc4648) {
  EXPECT_EQ(report::base64Encode(""), "");
  EXPECT_EQ(report::base64Encode("f"), "Zg==");
  EXPECT_EQ(report::base64Encode("fo"), "Zm8=");
  EXPECT_EQ(report::base64Encode("foo"), "Zm9v");
  EXPECT_EQ(report::base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(report::base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(report::base64Encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(report::base64Encode(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(Html, DataUriEmbedsTheFile) {
  ScratchDirectory dir;
  spit(dir.path() / "x.bin", "foobar");
  EXPECT_EQ(report::dataUri((dir.path() / "x.bin").string(), "image/png"), "data:image/png;base64,Zm9vYmFy");
  EXPECT_THROW(report::dataUri((dir.path() / "missing.png").string(), "image/png"), std::runtime_error);
}

TEST(Html, FormatsNumbers) {
  EXPECT_EQ(report::formatNumber(0.0620123), "0.06201");
  EXPECT_EQ(report::formatNumber(1001.0), "1001");
  EXPECT_EQ(report::formatNumber(-0.0), "0");
  EXPECT_EQ(report::formatNumber(std::nan("")), "-");
  EXPECT_EQ(report::formatNumber(12.345678, 3), "12.3");
  EXPECT_EQ(report::formatNumber(2.5e-7), "2.5e-07");
}

TEST(Html, JsonCellsNameTheirSource) {
  const io::Json summary = {{"estimators", {{"lpv", {{"rmse", 0.0123456}, {"settle_time", nullptr}}}}}, {"ok", true},
                            {"guarantee", "a < b"}};
  EXPECT_EQ(report::jsonCell(summary, "run.json", "/estimators/lpv/rmse"),
            "<td class=\"num\" data-src=\"run.json#/estimators/lpv/rmse\">0.01235</td>");
  EXPECT_EQ(report::jsonCell(summary, "run.json", "/estimators/lpv/settle_time"),
            "<td class=\"num\" data-src=\"run.json#/estimators/lpv/settle_time\">-</td>");
  EXPECT_EQ(report::jsonCell(summary, "run.json", "/ok"), "<td class=\"txt\" data-src=\"run.json#/ok\">yes</td>");
  EXPECT_EQ(report::jsonCell(summary, "run.json", "/guarantee"), "<td class=\"txt\" data-src=\"run.json#/guarantee\">a &lt; b</td>");
  EXPECT_EQ(report::jsonCell(summary, "run.json", "/estimators/smo/rmse"), "<td class=\"missing\">n/a</td>");
}

TEST(Html, PageIsCompleteAndEscapesItsTitle) {
  const std::string page = report::htmlPage("a <b>", "<p>body</p>");
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("<title>a &lt;b&gt;</title>"), std::string::npos);
  EXPECT_NE(page.find("<p>body</p>"), std::string::npos);
  EXPECT_NE(page.find("</html>"), std::string::npos);
}

}  // namespace
}  // namespace lpvfe::testing
