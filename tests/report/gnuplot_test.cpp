// report/gnuplot.h: the figure files, the PNG really shows a plot, gnuplot's failures are reported.
#include "lpvfe/report/gnuplot.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdlib>

#include "lpvfe/io/time_series.h"
#include "report/png_check.h"
#include "report/report_test_support.h"

namespace lpvfe::testing {
namespace {

io::TimeSeries sineData(std::size_t rows) {
  io::TimeSeries data;
  data.source = "test";
  std::vector<double> t, a, b;
  for (std::size_t i = 0; i < rows; ++i) {
    t.push_back(0.01 * static_cast<double>(i));
    a.push_back(std::sin(t.back()));
    b.push_back(0.5 * std::cos(3.0 * t.back()));
  }
  data.add("t", t);
  data.add("a", a);
  data.add("b", b);
  return data;
}

report::Figure twoPanels() {
  report::Figure figure;
  figure.name = "demo";
  figure.title = "A driver's demo: \"quotes\" & 'apostrophes'";
  figure.panels = {report::makePanel("signal a (m)", {{"a", "a (it's a sine)", report::Curve::Style::kSignal}}),
                   report::makePanel("signal b (N)", {{"b", "b", report::Curve::Style::kTruth}})};
  figure.panels[0].lines = {{0.5, "bound"}};
  figure.panels[1].y_range = std::make_pair(-1.0, 1.0);
  figure.panels[1].x_range = std::make_pair(1.0, 2.0);  // a zoom
  return figure;
}

class GnuplotEnvironment : public ::testing::Test {
 protected:
  void TearDown() override { unsetenv("LPVFE_GNUPLOT"); }
};

TEST_F(GnuplotEnvironment, RendersCsvScriptPngAndSvg) {
  ScratchDirectory dir;
  const report::RenderedFigure files = report::renderFigure(twoPanels(), sineData(500), dir.path().string(), report::findGnuplot());
  const PngStats png = pngStats(files.png);
  ASSERT_TRUE(png.decoded) << png.error;
  EXPECT_TRUE(looksLikeAPlot(png)) << png.distinct_colours << " colours, " << png.non_background_fraction;
  EXPECT_EQ(png.width, 1100u);
  EXPECT_NE(slurp(files.svg).find("<svg"), std::string::npos);
  const io::TimeSeries csv = io::readTimeSeries(files.csv);
  EXPECT_EQ(csv.names, (std::vector<std::string>{"t", "a", "b"}));
  EXPECT_EQ(csv.rows(), 500u);
  const std::string script = slurp(files.script);
  EXPECT_NE(script.find("\"A driver's demo: \\\"quotes\\\" & 'apostrophes'\""), std::string::npos) << "quotes escaped";
  EXPECT_NE(script.find("using 1:2"), std::string::npos);
  EXPECT_NE(script.find("using 1:3"), std::string::npos);
  EXPECT_NE(script.find("set xrange [1:2]"), std::string::npos) << "the zoom panel's own x range";
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "demo.gnuplot-stderr.txt"));
}

TEST_F(GnuplotEnvironment, AnEmptyPlotIsNotBlankOnlyWhenThereIsData) {
  // The blank check must be able to fail: an all-white image of the same size is rejected.
  ScratchDirectory dir;
  report::Figure figure = twoPanels();
  const report::RenderedFigure files = report::renderFigure(figure, sineData(50), dir.path().string(), report::findGnuplot());
  ASSERT_TRUE(looksLikeAPlot(pngStats(files.png)));
  PngStats blank;
  blank.decoded = true;
  blank.width = 1100;
  blank.height = 600;
  blank.distinct_colours = 1;
  EXPECT_FALSE(looksLikeAPlot(blank));
}

TEST_F(GnuplotEnvironment, AMissingColumnIsTheCallersBug) {
  ScratchDirectory dir;
  report::Figure figure = twoPanels();
  figure.panels[0].curves[0].column = "nope";
  EXPECT_THROW(report::renderFigure(figure, sineData(10), dir.path().string(), report::findGnuplot()), std::invalid_argument);
}

TEST_F(GnuplotEnvironment, GnuplotWarningsAndFailuresAreErrorsQuotingGnuplot) {
  ScratchDirectory dir;
  const auto fake = dir.path() / "fake-gnuplot";
  spit(fake, "#!/bin/sh\nif [ \"$1\" = --version ]; then echo 'gnuplot 5.4'; exit 0; fi\necho 'line 7: fake trouble' >&2\nexit 0\n");
  ::chmod(fake.c_str(), 0755);
  setenv("LPVFE_GNUPLOT", fake.c_str(), 1);
  const std::string gnuplot = report::findGnuplot();
  EXPECT_EQ(gnuplot, fake.string());
  try {
    report::renderFigure(twoPanels(), sineData(10), dir.path().string(), gnuplot);
    FAIL() << "stderr output must fail the figure";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("fake trouble"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("demo.gp"), std::string::npos) << error.what();
  }
  spit(fake, "#!/bin/sh\nif [ \"$1\" = --version ]; then exit 0; fi\nexit 3\n");
  try {
    report::renderFigure(twoPanels(), sineData(10), dir.path().string(), gnuplot);
    FAIL() << "a non-zero exit must fail the figure";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("exit status 3"), std::string::npos) << error.what();
  }
  spit(fake, "#!/bin/sh\nexit 0\n");  // runs, but draws nothing
  EXPECT_THROW(report::renderFigure(twoPanels(), sineData(10), dir.path().string(), gnuplot), std::runtime_error);
}

TEST_F(GnuplotEnvironment, AMissingGnuplotSaysWhatToInstall) {
  setenv("LPVFE_GNUPLOT", "/nonexistent/gnuplot", 1);
  try {
    report::findGnuplot();
    FAIL();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("gnuplot-nox"), std::string::npos) << error.what();
  }
}

TEST(Decimate, KeepsFirstAndLastRowsAndBoundsTheCount) {
  const io::TimeSeries data = sineData(10001);
  const io::TimeSeries small = report::decimate(data, 1000);
  EXPECT_LE(small.rows(), 1000u);
  EXPECT_GE(small.rows(), 500u);
  EXPECT_EQ(small.column("t").front(), data.column("t").front());
  EXPECT_EQ(small.column("t").back(), data.column("t").back());
  EXPECT_EQ(small.names, data.names);
  EXPECT_EQ(report::decimate(data, 20000).rows(), data.rows());
}

}  // namespace
}  // namespace lpvfe::testing
