// Tests of report/record_figures.hpp: the figures of the compression records as read.
#include "swelldem/report/record_figures.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "support/files.hpp"
#include "support/machine_records.hpp"
#include "swelldem/fit/synthetic.hpp"
#include "swelldem/report/plot.hpp"

namespace fs = std::filesystem;

namespace swelldem::report {
namespace {

fs::path tmp(const std::string& name) {
  const fs::path d = fs::path(SWELLDEM_TEST_TMP) / "record_figures";
  fs::create_directories(d);
  fs::remove_all(d / name);
  return d / name;
}

// Machine records: 5-20 um of travel in air, a tare of up to 2 mN, 1 mN of noise.
fit::SyntheticOptions machine_records() {
  fit::SyntheticOptions o;
  o.x = {0.0405, 0.181};
  o.tests_per_group = 4;
  return test::as_machine_records(o);
}

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

TEST(RecordFigures, NamedAfterTheWaterContentInTheFilesWords) {
  fit::CompressionData d = fit::make_compression_data(fit::synthesize_compression(machine_records()), {});
  EXPECT_EQ(curves_figure_name(d, 0), "curves_x0.0405.png");
  EXPECT_EQ(curves_figure_name(d, 1), "curves_x0.181.png");
  d.units.water = "w_percent";
  EXPECT_EQ(curves_figure_name(d, 0), "curves_w4.05.png");
  EXPECT_EQ(curves_figure_name(d, 1), "curves_w18.1.png");
}

TEST(RecordFigures, OneWholeFigurePerWaterContentAndNoCyclesFigureForTestsThatLoadOnce) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const fit::CompressionData d = fit::make_compression_data(fit::synthesize_compression(machine_records()), {});
  const fs::path dir = tmp("single");
  io::OutputDir out(dir);
  const auto names = write_record_figures(out, d);
  out.commit();
  ASSERT_EQ(names.size(), d.groups.size());
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    EXPECT_EQ(names[g], curves_figure_name(d, g));
    EXPECT_TRUE(test::is_whole_png(dir / names[g])) << names[g];
  }
  EXPECT_EQ(files_in(dir).count("cycles.png"), 0u);
}

TEST(RecordFigures, CyclicTestsGetTheCyclesFigure) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  fit::SyntheticOptions o = machine_records();
  o.breaks = 0;
  o.tests_per_group = 2;
  o.cycles = 7;
  o.unloading_ratio = 1.2;
  const fit::CompressionData d = fit::make_compression_data(fit::synthesize_compression(o), {});
  ASSERT_GT(d.cycles.tests, 0u);
  const fs::path dir = tmp("cyclic");
  io::OutputDir out(dir);
  const auto names = write_record_figures(out, d);
  out.commit();
  ASSERT_EQ(names.size(), d.groups.size() + 1);
  EXPECT_EQ(names.back(), "cycles.png");
  for (const auto& n : names) EXPECT_TRUE(test::is_whole_png(dir / n)) << n;
}

}  // namespace
}  // namespace swelldem::report
