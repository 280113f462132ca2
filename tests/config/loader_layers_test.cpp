// A configuration from layers: a base file with overlay files and KEY=VALUE settings on top, in
// order. What merges and what is replaced, which layer each error is reported in (its file, line
// and column, or the setting's text), and what a layer may not do (a key twice, a setting that is
// no KEY=VALUE). The single-file loader's own rules are loader_errors_test.cpp's.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "contourd/config/loader.hpp"
#include "minimal_config.hpp"

namespace contourd::config {
namespace {

using test::minimal_yaml;

class Layers : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("contourd-layers-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    base_ = write("base.yaml", minimal_yaml);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, std::string_view text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  /// The base file with `above` on top.
  Sources sources(std::vector<Source> above) const { return Sources{base_, std::move(above)}; }
  /// Every message of a refused configuration, the temporary folder shown as "D".
  std::string errors_of(std::vector<Source> above) const {
    const LoadResult r = load(sources(std::move(above)));
    EXPECT_FALSE(r.ok());
    std::string e = r.error().str();
    const std::string d = dir_.string();
    for (std::size_t at; (at = e.find(d)) != std::string::npos;) e.replace(at, d.size(), "D");
    return e;
  }

  std::filesystem::path dir_;
  std::string base_;
};

TEST_F(Layers, WithoutLayersTheBaseFileLoadsAsAlone) {
  const LoadResult layered = load(sources({}));
  const LoadResult alone = load_file(base_);
  ASSERT_TRUE(layered.ok()) << layered.error().str();
  EXPECT_EQ(layered.value().source_path, base_);
  EXPECT_EQ(layered.value().control.dz.P, alone.value().control.dz.P);
}

TEST_F(Layers, MapsMergeKeyByKeyAndTheLastLayerWins) {
  const std::string gains =
      write("gains.yaml", "control:\n  dz:\n    P: 0.1\n    I: 0.01\n    integral_limit_mm: 1\n");
  const std::string more = write("more.yaml", "control:\n  dz:\n    P: 0.12\n");
  const LoadResult r = load(
      sources({Source::file(gains), Source::file(more), Source::setting("control.theta_x.P=0.2")}));
  ASSERT_TRUE(r.ok()) << r.error().str();
  const Config& c = r.value();
  EXPECT_EQ(c.control.dz.P, 0.12);          // more.yaml over gains.yaml
  EXPECT_EQ(c.control.dz.I, 0.01);          // gains.yaml, not replaced above it
  EXPECT_EQ(c.control.dz.output_limit, 3);  // the base's, beside the keys the layers set
  EXPECT_EQ(c.control.theta_x.P, 0.2);      // the setting
  EXPECT_EQ(c.control.theta_y.P, 0.25);     // the base's
  EXPECT_EQ(c.source_path, base_ + " + " + gains + " + " + more + " + --set control.theta_x.P=0.2");
}

TEST_F(Layers, ALaterSettingWinsOverAnEarlierOverlayAndTheOrderIsKept) {
  const std::string gains = write("gains.yaml", "control:\n  dz:\n    P: 0.1\n");
  const LoadResult set_last =
      load(sources({Source::file(gains), Source::setting("control.dz.P=0.3")}));
  const LoadResult file_last =
      load(sources({Source::setting("control.dz.P=0.3"), Source::file(gains)}));
  ASSERT_TRUE(set_last.ok() && file_last.ok());
  EXPECT_EQ(set_last.value().control.dz.P, 0.3);
  EXPECT_EQ(file_last.value().control.dz.P, 0.1);
}

TEST_F(Layers, AListIsReplacedWholeNotMerged) {
  const LoadResult r =
      load(sources({Source::setting("sensors.channels.dz.calibration=[[450, -8], [2850, 8]]")}));
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(r.value().sensors.dz.calibration[0].mV, 450);
  EXPECT_EQ(r.value().sensors.dz.calibration[1].value, 8);
}

TEST_F(Layers, AnOverlaysMistakeIsReportedInTheOverlayWithItsLineAndColumn) {
  const std::string bad = write("bad.yaml",
                                "# a comment\n"
                                "control:\n"
                                "  dz:\n"
                                "    Kp: 0.1\n"
                                "    P: -1\n");
  EXPECT_EQ(errors_of({Source::file(bad)}),
            "D/bad.yaml:4:5: control.dz.Kp: unknown key; allowed keys: P, I, D, setpoint_mm, "
            "derivative_filter_s, integral_limit_mm, output_limit_mm, anti_windup, "
            "tracking_time_s\n"
            "D/bad.yaml:5:8: control.dz.P: -1 is out of range; allowed 0 or more");
}

TEST_F(Layers, ASettingsMistakeIsReportedAsTheSettingWithoutALine) {
  EXPECT_EQ(errors_of({Source::setting("control.dz.P=abc")}),
            "--set control.dz.P=abc: control.dz.P: expected a number, got 'abc'");
  EXPECT_EQ(errors_of({Source::setting("control.dz.Q=1")}),
            "--set control.dz.Q=1: control.dz.Q: unknown key; allowed keys: P, I, D, "
            "setpoint_mm, derivative_filter_s, integral_limit_mm, output_limit_mm, anti_windup, "
            "tracking_time_s");
}

TEST_F(Layers, ASettingThatIsNoKeyEqualsValueIsRefusedSayingWhatIsAllowed) {
  for (const char* bad : {"control.dz.P", "=1", "control..P=1", "control.dz P=1"}) {
    EXPECT_EQ(errors_of({Source::setting(bad)}),
              "--set " + std::string(bad) +
                  ": expected KEY=VALUE with a dotted key path of plain names (control.dz.P=0.2)")
        << bad;
  }
  EXPECT_EQ(errors_of({Source::setting("control.dz.P=[1, 2")})
                .rfind("--set control.dz.P=[1, 2: control.dz.P: the value is not valid YAML: ", 0),
            0u);
}

TEST_F(Layers, AKeyGivenTwiceInALayerIsReportedThere) {
  const std::string twice = write("twice.yaml", "control:\n  dz:\n    P: 0.1\n    P: 0.2\n");
  EXPECT_EQ(errors_of({Source::file(twice)}),
            "D/twice.yaml:4:5: control.dz.P: duplicate key; first given at line 3");
}

TEST_F(Layers, AMissingOrBrokenOverlayIsReportedWithItsPathAndNothingLoads) {
  const std::string broken = write("broken.yaml", "control: [1\n");
  const std::string e =
      errors_of({Source::file(dir_.string() + "/absent.yaml"), Source::file(broken)});
  EXPECT_NE(e.find("D/absent.yaml: cannot read: No such file or directory"), std::string::npos)
      << e;
  EXPECT_NE(e.find("D/broken.yaml:2:1: not valid YAML: "), std::string::npos) << e;
}

TEST_F(Layers, ErrorsComeInLayerOrderThenLineOrder) {
  const std::string a = write("a.yaml", "control:\n  theta_x:\n    P: -2\n");
  const std::string e = errors_of(
      {Source::file(a), Source::setting("control.dz.P=-1"), Source::setting("cycle.period_s=9")});
  EXPECT_EQ(e,
            "D/a.yaml:3:8: control.theta_x.P: -2 is out of range; allowed 0 or more\n"
            "--set control.dz.P=-1: control.dz.P: -1 is out of range; allowed 0 or more\n"
            "--set cycle.period_s=9: cycle.period_s: 9 is out of range; allowed 0.001 to 1 s");
}

TEST_F(Layers, TheListingNamesWhereEachValueCameFrom) {
  const std::string gains = write("gains.yaml", "control:\n  dz:\n    P: 0.1\n");
  const Listing l = list(sources({Source::file(gains), Source::setting("robot.port=11020")}));
  ASSERT_TRUE(l.ok()) << l.error().str();
  const std::string& text = l.value();
  auto line_of = [&](const std::string& start) {
    const std::size_t at = text.find(start);
    return at == std::string::npos ? std::string() : text.substr(at, text.find('\n', at) - at);
  };
  EXPECT_NE(line_of("    P: 0.1 ").find("# " + gains + ":3"), std::string::npos) << text;
  EXPECT_NE(line_of("  port: 11020").find("# --set robot.port=11020"), std::string::npos) << text;
  EXPECT_NE(line_of("  period_s: 0.15").find("# " + base_ + ":2"), std::string::npos) << text;
}

}  // namespace
}  // namespace contourd::config
