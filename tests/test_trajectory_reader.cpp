// parse_trajectory_csv: reads back what trajectory_csv writes; one-line errors otherwise.
#include <gtest/gtest.h>

#include "boomgov/report/run_report.hpp"
#include "boomgov/report/trajectory_reader.hpp"

namespace boomgov::report {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_trajectory_csv(text, "traj.csv");
  } catch (const TrajectoryFormatError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    return m;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

TEST(TrajectoryReader, ReadsBackTheWritersOutput) {
  SimulationResult result;
  for (int i = 0; i < 5; ++i) {
    TrajectorySample s;
    s.time = 0.01 * i;
    s.x << 0.01 * i, -0.02, 1.0 + i, -0.5, 0, 0, 0, 0;
    s.load = Vector3(1.0 * i, 2.0, -3.25);
    result.samples.push_back(s);
  }
  const TrajectoryTable t = parse_trajectory_csv(trajectory_csv(result), "traj.csv");
  ASSERT_EQ(t.rows.size(), 5u);
  EXPECT_TRUE(t.has_recorded_load);
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(t.rows[static_cast<std::size_t>(i)].time, 0.01 * i);
    EXPECT_NEAR((t.rows[static_cast<std::size_t>(i)].q - result.samples[static_cast<std::size_t>(i)].x.head<4>()).norm(), 0, 1e-8);
    EXPECT_NEAR((t.rows[static_cast<std::size_t>(i)].recorded_load - result.samples[static_cast<std::size_t>(i)].load).norm(), 0, 1e-8);
  }
}

TEST(TrajectoryReader, ColumnsByNameAndOptionalLoad) {
  const TrajectoryTable t = parse_trajectory_csv("theta4,theta3,note,theta2,theta1,t\r\n1,2,x,0.1,0.2,0\r\n1,2,y,0,0,0.5\r\n", "s");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_FALSE(t.has_recorded_load);
  EXPECT_EQ(t.rows[0].q, Vector4(0.2, 0.1, 2, 1));
}

TEST(TrajectoryReader, BadInputNamesLineColumnAndProblem) {
  const std::string header = "t,theta1,theta2,theta3,theta4\n";
  EXPECT_EQ(error_of(""), "traj.csv:1: (header): empty file");
  EXPECT_EQ(error_of(header), "traj.csv:1: (rows): no samples after the header");
  EXPECT_EQ(error_of("t,theta1,theta2,theta4\n0,0,0,0\n"),
            "traj.csv:1: theta3: missing column (a trajectory.csv from 'boomgov run' has it)");
  EXPECT_EQ(error_of(header + "0,0,0,1.2,x\n"), "traj.csv:2: theta4: not a number: 'x'");
  EXPECT_EQ(error_of(header + "0,0,0,1.2,\n"), "traj.csv:2: theta4: not a number: ''");
  EXPECT_EQ(error_of(header + "0,0,0,1.2,1e999\n"), "traj.csv:2: theta4: not a number: '1e999'");
  EXPECT_EQ(error_of(header + "0,0,0,1.2,nan\n"), "traj.csv:2: theta4: not finite: 'nan'");
  EXPECT_EQ(error_of(header + "0,0,0,1.2,1\n1,0,0\n"), "traj.csv:3: (row): has 3 cells, the header 5");
  EXPECT_EQ(error_of(header + "0,0,0,1.2,1\n0,0,0,1.2,1\n"), "traj.csv:3: t: must increase from row to row");
  EXPECT_EQ(error_of(header + "0,0.8,0.8,1.2,1\n"),
            "traj.csv:2: theta1/theta2: swing outside the pendulum's domain (theta1^2 + theta2^2 >= 1)");
  EXPECT_EQ(error_of("t,t,theta1,theta2,theta3,theta4\n"), "traj.csv:1: t: column given twice");
  EXPECT_EQ(error_of("t,theta1,theta2,theta3,theta4,load_x\n0,0,0,1,1,1\n"),
            "traj.csv:1: load_x/load_y/load_z: give all three columns or none");
  EXPECT_EQ(error_of(header + "0,0,0,1.2,\x01\xff\n"), "traj.csv:2: theta4: not a number: '?" "?'");
}

TEST(TrajectoryReader, ArbitraryBytesNeverCrash) {
  std::string text = "t,theta1,theta2,theta3,theta4\n0,0,0,1,1\n";
  unsigned state = 7;
  for (int round = 0; round < 2000; ++round) {
    std::string mutated = text;
    const int edits = 1 + round % 5;
    for (int e = 0; e < edits && !mutated.empty(); ++e) {
      state = state * 1103515245u + 12345u;
      mutated[(state >> 8) % mutated.size()] = static_cast<char>(state >> 20);
    }
    try {
      parse_trajectory_csv(mutated, "fuzz");
    } catch (const TrajectoryFormatError&) {
    }
  }
}

}  // namespace
}  // namespace boomgov::report
