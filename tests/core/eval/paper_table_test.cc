#include "core/eval/paper_table.h"

#include <gtest/gtest.h>

namespace camloc::eval {
namespace {

PoseError Err(double x, double y, double z, double roll_deg, double yaw_deg) {
  // Built through ComputePoseError so the fields are consistent with each other.
  const Pose delta = Pose::FromRollPitchYaw(DegToRad(roll_deg), 0, DegToRad(yaw_deg), Eigen::Vector3d(x, y, z));
  return ComputePoseError(delta, Pose());
}

TableEntry Entry(const std::string& source, const std::string& training, const std::string& method,
                 std::vector<PoseError> errors) {
  TableEntry e;
  e.source = source;
  e.training = training;
  e.method = method;
  e.errors = std::move(errors);
  return e;
}

TEST(PaperTableTest, RowsFollowThePaperOrderAndPoolFrames) {
  std::vector<TableEntry> entries{
      Entry("custom", "-", "enforcenet", {Err(0, 0, 0, 0, 0)}),
      Entry("DPDT", "-", "nmi", {Err(0.3, 0, 0, 0, 0)}),
      Entry("SPST", "-", "poseregression", {Err(0, 0.2, 0, 0, 0)}),
      Entry("SPST", "-", "enforcenet", {Err(0.1, 0, 0, 0, 0)}),
      Entry("SPDT", "pure", "enforcenet", {Err(0, 0, 0.4, 0, 0)}),
      Entry("SPST", "-", "enforcenet", {Err(0.3, 0, 0, 0, 0)}),  // second sequence: pooled
      Entry("SPDT", "mix", "enforcenet", {Err(0, 0, 0.2, 0, 0)}),
  };
  const auto rows = BuildPaperTable(entries);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].source + "/" + rows[0].method, "SPST/enforcenet");
  EXPECT_EQ(rows[1].source + "/" + rows[1].method, "SPST/poseregression");
  EXPECT_EQ(rows[2].source + "/" + rows[2].training, "SPDT/mix");  // trainings by name
  EXPECT_EQ(rows[3].source + "/" + rows[3].training, "SPDT/pure");
  EXPECT_EQ(rows[4].source, "DPDT");
  EXPECT_EQ(rows[5].source, "custom");  // unknown sources last
  EXPECT_EQ(rows[0].num_frames, 2u);
  EXPECT_NEAR(rows[0].trans, 0.2, 1e-12);  // mean of 0.1 and 0.3
  EXPECT_NEAR(rows[0].x, 0.2, 1e-12);
  EXPECT_NEAR(rows[0].y, 0.0, 1e-12);

  TableOptions cm;
  cm.centimetres = true;
  cm.statistic = TableStatistic::kRmse;
  EXPECT_NEAR(BuildPaperTable(entries, cm)[0].trans, 100 * std::sqrt(0.05), 1e-9);
}

TEST(PaperTableTest, MarkdownAndCsvFormat) {
  // One frame: 3 cm along z, roll 1 deg, yaw 2 deg.
  const auto rows = BuildPaperTable({Entry("SPST", "-", "enforcenet", {Err(0, 0, 0.03, 1.0, 2.0)})});
  const PoseError e = Err(0, 0, 0.03, 1.0, 2.0);
  ASSERT_EQ(rows.size(), 1u);
  TableOptions o;
  o.precision = 2;
  char rot[32];
  std::snprintf(rot, sizeof(rot), "%.2f", e.rot_deg());  // combined angle of roll 1 and yaw 2
  const std::string md = FormatMarkdown(rows, o);
  const std::string expected =
      "| Source | Training | Method | Frames | E_trans (m) | E_rotation (deg) | E_x (m) | E_y (m) | E_z (m) | "
      "E_roll (deg) | E_pitch (deg) | E_yaw (deg) |\n"
      "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n"
      "| SPST | - | enforcenet | 1 | 0.03 | " + std::string(rot) + " | 0.00 | 0.00 | 0.03 | 1.00 | 0.00 | 2.00 |\n";
  EXPECT_EQ(md, expected);
  EXPECT_EQ(std::string(rot), "2.24");  // sqrt(1 + 4) deg to first order, within rounding

  const std::string csv = FormatCsv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "Source,Training,Method,Frames,E_trans (m),E_rotation (deg),E_x (m),E_y (m),E_z (m),E_roll (deg),"
            "E_pitch (deg),E_yaw (deg)");
  EXPECT_NE(csv.find("\nSPST,-,enforcenet,1,0.03,"), std::string::npos) << csv;

  // Names with commas are quoted in CSV, pipes escaped in Markdown.
  const auto odd = BuildPaperTable({Entry("a,b", "x|y", "m\"q", {Err(0, 0, 0, 0, 0)})});
  EXPECT_NE(FormatCsv(odd).find("\n\"a,b\",x|y,\"m\"\"q\",1,"), std::string::npos) << FormatCsv(odd);
  EXPECT_NE(FormatMarkdown(odd).find("| a,b | x\\|y |"), std::string::npos) << FormatMarkdown(odd);
}

TEST(PaperTableTest, IterationMedians) {
  TableEntry a = Entry("SPST", "-", "enforcenet", {});
  a.iterations = {{Err(0.5, 0, 0, 0, 0), Err(0.3, 0, 0, 0, 0)}, {Err(0.1, 0, 0, 0, 0)}};
  TableEntry b = Entry("SPST", "-", "enforcenet", {});
  b.iterations = {{Err(0.4, 0, 0, 0, 0)}, {Err(0.2, 0, 0, 0, 0)}, {Err(0.05, 0, 0, 0, 0)}};
  TableEntry no_iterations = Entry("SPST", "-", "nmi", {Err(0, 0, 0, 0, 0)});
  const auto rows = BuildIterationTable({a, b, no_iterations});
  ASSERT_EQ(rows.size(), 1u);  // nmi has none
  ASSERT_EQ(rows[0].median_trans.size(), 3u);
  EXPECT_NEAR(rows[0].median_trans[0], 0.4, 1e-12);   // median of 0.5 0.3 0.4
  EXPECT_NEAR(rows[0].median_trans[1], 0.15, 1e-12);  // median of 0.1 0.2
  EXPECT_NEAR(rows[0].median_trans[2], 0.05, 1e-12);
  const std::string md = FormatIterationMarkdown(rows);
  EXPECT_EQ(md.substr(0, md.find('\n')),
            "| Source | Training | Method | it 1 E_trans (m) | it 1 E_rotation (deg) | it 2 E_trans (m) | "
            "it 2 E_rotation (deg) | it 3 E_trans (m) | it 3 E_rotation (deg) |");
  EXPECT_NE(md.find("| SPST | - | enforcenet | 0.400 | 0.000 | 0.150 | 0.000 | 0.050 | 0.000 |"), std::string::npos)
      << md;
  const std::string csv = FormatIterationCsv(rows);
  EXPECT_EQ(csv, "source,training,method,iteration,median_trans_m,median_rot_deg\n"
                 "SPST,-,enforcenet,1,0.4,0\nSPST,-,enforcenet,2,0.15,0\nSPST,-,enforcenet,3,0.05,0\n");
}

}  // namespace
}  // namespace camloc::eval
