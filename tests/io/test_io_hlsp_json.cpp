// The hlsp-v1 / hlsp-seq-v1 readers: contents, bound detection, and one-line errors that name
// the file and the place.
#include <ahqp/io/hlsp_json.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace ahqp::io {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("ahqp_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}

const char* kValid = R"({"format": "hlsp-v1", "name": "t", "kind": "k", "n": 3,
  "levels": [
    {"name": "limits", "A": [], "b": [], "C": [[0, 2, 0], [1, 1, 0]], "lower": [-1, null], "upper": [1, 4]},
    {"name": "task", "A": [[1, 0, 1]], "b": [2], "C": [], "lower": [], "upper": []}],
  "reference": {"x": [1, 0, 1], "x_unique": false, "violation": [0, 0]}})";

std::string error_of(const std::string& name, const std::string& text) {
  try {
    read_hlsp_problem(write_file(name, text));
  } catch (const HlspFileError& e) {
    return e.what();
  }
  return "no error";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(HlspJson, ReadsLevelsBoundsAndReference) {
  const HlspInstance instance = read_hlsp_problem(write_file("valid.json", kValid));
  const solver::HlspProblem& p = instance.problem;
  ASSERT_EQ(p.num_variables(), 3);
  ASSERT_EQ(p.num_levels(), 2);
  EXPECT_EQ(p.level(0).name(), "limits");
  // [0, 2, 0] has one non-zero: a bound row 2·x1 ∈ [-1, 1]; [1, 1, 0] stays general.
  ASSERT_EQ(p.level(0).num_bounds(), 1);
  EXPECT_EQ(p.level(0).bound_index()(0), 1);
  EXPECT_EQ(p.level(0).bound_coefficient()(0), 2.0);
  EXPECT_EQ(p.level(0).bound_lower()(0), -1.0);
  ASSERT_EQ(p.level(0).num_inequalities(), 1);
  EXPECT_TRUE(std::isinf(p.level(0).lower()(0)));
  EXPECT_EQ(p.level(0).upper()(0), 4.0);
  EXPECT_EQ(p.level(1).A()(0, 2), 1.0);
  EXPECT_EQ(p.level(1).b()(0), 2.0);
  EXPECT_TRUE(instance.reference.present);
  EXPECT_EQ(instance.reference.x(2), 1.0);
  EXPECT_EQ(instance.reference.violation.size(), 2u);
  EXPECT_EQ(p.validate(), solver::HlspError::kNone);
}

TEST(HlspJson, RowOfWrongLengthIsNamed) {
  EXPECT_EQ(error_of("short.json", replaced(kValid, "[1, 1, 0]", "[1, 1]")),
            "ahqp_test_short.json: levels[0].C[1]: expected 3 numbers, got 2");
}

TEST(HlspJson, CrossedBoundsAreNamed) {
  EXPECT_EQ(error_of("crossed.json", replaced(kValid, "[-1, null]", "[2, null]")),
            "ahqp_test_crossed.json: levels[0]: lower[0] > upper[0] (2 > 1)");
}

TEST(HlspJson, NaNAndInfinityTokensAreNamed) {
  const std::string nan = error_of("nan.json", replaced(kValid, "[2]", "[NaN]"));
  EXPECT_NE(nan.find("ahqp_test_nan.json: invalid JSON at line 4"), std::string::npos) << nan;
  EXPECT_NE(nan.find("NaN and Infinity are not allowed"), std::string::npos) << nan;
  const std::string inf = error_of("inf.json", replaced(kValid, "[2]", "[Infinity]"));
  EXPECT_NE(inf.find("NaN and Infinity are not allowed"), std::string::npos) << inf;
}

TEST(HlspJson, FormatListLengthsAndTypesAreChecked) {
  EXPECT_EQ(error_of("format.json", replaced(kValid, "hlsp-v1", "hlsp-v2")),
            "ahqp_test_format.json: format: expected \"hlsp-v1\", got \"hlsp-v2\"");
  EXPECT_EQ(error_of("b.json", replaced(kValid, "\"b\": [2]", "\"b\": [2, 3]")),
            "ahqp_test_b.json: levels[1].b: expected 1 entries (one per row of A), got 2");
  EXPECT_EQ(error_of("n.json", replaced(kValid, "\"n\": 3", "\"n\": 0")),
            "ahqp_test_n.json: n: expected an integer in [1, 2000] (the size cap: the solver's "
            "workspace grows as n^2), got 0");
  EXPECT_EQ(error_of("str.json", replaced(kValid, "[1, 0, 1]]", "[1, \"a\", 1]]")),
            "ahqp_test_str.json: levels[1].A[0][1]: expected a number, got a string");
  EXPECT_EQ(error_of("missing.json", "{\"format\": \"hlsp-v1\", \"n\": 2}"),
            "ahqp_test_missing.json: levels: missing");
  // Duplicate keys are refused (nlohmann alone keeps the last value, so a second "b" silently
  // replaced the first), at the top level and inside a level.
  EXPECT_EQ(error_of("dup.json", replaced(kValid, "\"n\": 3", "\"n\": 3, \"n\": 4")),
            "ahqp_test_dup.json: duplicate key \"n\": each key may be given once in an object (the "
            "first value would be lost)");
  const std::string nested =
      error_of("dup2.json", replaced(kValid, "\"b\": [2]", "\"b\": [2], \"b\": [5]"));
  EXPECT_NE(nested.find("duplicate key \"b\" (in an object under \"levels\")"), std::string::npos)
      << nested;
  // The same key in two different objects is fine.
  EXPECT_EQ(error_of("ok.json", kValid), "no error");
  const std::string broken = error_of("broken.json", "{\"format\": ");
  EXPECT_NE(broken.find("invalid JSON at line 1"), std::string::npos) << broken;
  EXPECT_EQ(error_of("none.json", "").find("ahqp_test_none.json: invalid JSON"), 0u);
  try {
    read_hlsp_problem("/nonexistent/dir/p.json");
    FAIL() << "no error";
  } catch (const HlspFileError& e) {
    EXPECT_EQ(std::string(e.what()), "p.json: cannot open the file");
  }
}

TEST(HlspJson, SequenceKeepsLevelsByNameWhenATaskIsTakenOut) {
  const std::string text = R"({"format": "hlsp-seq-v1", "name": "s", "n": 2, "dt": 0.001, "ticks": [
    {"levels": [{"name": "a", "A": [[1, 0]], "b": [1], "C": [], "lower": [], "upper": []},
                {"name": "b", "A": [[0, 1]], "b": [2], "C": [], "lower": [], "upper": []},
                {"name": "c", "A": [[1, 1]], "b": [0], "C": [], "lower": [], "upper": []}],
     "reference": {"x": [1, 2], "x_unique": true, "violation": [0, 0, 3]}},
    {"levels": [{"name": "a", "A": [[1, 0]], "b": [1], "C": [], "lower": [], "upper": []},
                {"name": "c", "A": [[1, 1], [1, -1]], "b": [0, 0], "C": [], "lower": [], "upper": []}],
     "reference": {"x": [1, -1], "x_unique": true, "violation": [0, 2]}}]})";
  const HlspSequence s = read_hlsp_sequence(write_file("seq.json", text));
  ASSERT_EQ(s.ticks.size(), 2u);
  EXPECT_EQ(s.level_names, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(s.capacity.levels[2].max_equalities, 2);
  EXPECT_EQ(s.ticks[1].level_of, (std::vector<int>{0, 2}));
  EXPECT_EQ(s.ticks[1].problem.level(1).num_equalities(), 0);  // "b" is empty in tick 1
  EXPECT_EQ(s.ticks[1].problem.level(2).num_equalities(), 2);
  EXPECT_EQ(s.ticks[1].reference.violation.size(), 2u);
  const std::string bad = replaced(text, "[[1, 1], [1, -1]]", "[[1, 1], [1]]");
  try {
    read_hlsp_sequence(write_file("seqbad.json", bad));
    FAIL() << "no error";
  } catch (const HlspFileError& e) {
    EXPECT_EQ(std::string(e.what()),
              "ahqp_test_seqbad.json: ticks[1].levels[1].A[1]: expected 2 numbers, got 1");
  }
}

}  // namespace
}  // namespace ahqp::io
