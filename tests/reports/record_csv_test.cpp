// CSV from record declarations (reports/record_csv.h): the columns are the declared fields, in
// order, formatted as declared; and trials.csv's and figure_trace.csv's columns are those of the
// records' declarations (a field added to TrialRecord reaches trials.csv).
#include "reports/record_csv.h"

#include <gtest/gtest.h>

#include "common/records.h"

namespace mmrl::reports {
namespace {

struct Probe {
  int n = 0;
  bool ok = false;
  double x = 0.0, derived = 0.0;
  std::string name;
  std::vector<double> gates;

  template <class V>
  static void Fields(V& v) {
    using records::Col;
    v("n", &Probe::n, Col("a count"));
    v("ok", &Probe::ok, Col("a flag"));
    v("x", &Probe::x, Col("a real", "m").Csv("{:.3f}"));
    v("derived", &Probe::derived, Col("follows from x").NotInCsv());
    v("name", &Probe::name, Col("text"));
    v("gates", &Probe::gates, Col("per module").Csv("{:.2g}"));
  }
};

TEST(RecordCsv, ColumnsAreTheDeclaredFieldsFormattedAsDeclared) {
  const CsvSpread spread{{"gates", {"gate_a", "gate_b", "gate_c"}}};
  EXPECT_EQ(CsvHeader<Probe>(spread), "n,ok,x,name,gate_a,gate_b,gate_c");
  Probe p{7, true, 1.23456, 99.0, "left, fast \"x\"", {0.5, 0.25}};
  EXPECT_EQ(CsvRow(p, spread), "7,1,1.235,\"left, fast \"\"x\"\"\",0.5,0.25,0");
  p.name = "stop";
  p.ok = false;
  EXPECT_EQ(CsvRow(p, spread), "7,0,1.235,stop,0.5,0.25,0");
  EXPECT_EQ(CsvHeader<Probe>(), "n,ok,x,name") << "an unspread vector has no columns";
}

TEST(RecordCsv, TheRunFilesColumnsAreTheRecordsDeclarations) {
  EXPECT_EQ(CsvHeader<records::TrialRecord>(),
            "seed,outcome,steps,collided,final_ball_distance,final_opponent_distance");
  records::TrialRecord t;
  t.seed = 18446744073709551615ull;
  t.outcome = "caught";
  t.steps = 12;
  t.final_ball_distance = 0.1;
  t.final_opponent_distance = 2.0 / 3.0;
  EXPECT_EQ(CsvRow(t), "18446744073709551615,caught,12,0,0.10000000000000001,0.66666666666666663");
  EXPECT_EQ(CsvHeader<records::TraceRow>({{"gates", {"gate_stop"}}}),
            "step,robot_x,robot_y,robot_theta,ball_x,ball_y,opp_x,opp_y,behaviour,module,gate_stop");
  EXPECT_EQ(CsvHeader<records::StopRecord>(), "baseline,alpha,block,trials,e_value,agent_wins,baseline_wins,decided");
  // figure_trace.csv's bytes: positions to 6 decimals, gates to 6 digits, a missing gate 0.
  records::TraceRow row;
  row.step = 3;
  row.robot_x = 2.2012981;
  row.robot_theta = -1.0 / 3.0;
  row.opp_y = 4.0;
  row.behaviour = 1;
  row.module = -1;
  row.gates = {1.0 / 3.0, 0.30486291};
  EXPECT_EQ(CsvRow(row, {{"gates", {"gate_stop", "gate_left", "gate_right"}}}),
            "3,2.201298,0.000000,-0.333333,0.000000,0.000000,0.000000,4.000000,1,-1,0.333333,0.304863,0");
  records::StopRecord stop{"one-module, \"b\"", 0.05, 100, 300, 21.5, 12, 2, true};
  EXPECT_EQ(CsvRow(stop), "\"one-module, \"\"b\"\"\",0.05,100,300,21.5,12,2,1");
}

}  // namespace
}  // namespace mmrl::reports
