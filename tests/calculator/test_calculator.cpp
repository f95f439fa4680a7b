// End-to-end tests of liquid-bridge-calc: doc/physics.md section 1's reference
// values through the program, and its error handling (messages naming the
// line, exit codes). The binary's path comes from CMake (LIQUID_BRIDGE_CALC).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct CalcRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs the calculator with `args`, feeding `input` on stdin.
CalcRun run_calc(const std::string& input, const std::string& args = "") {
  char in_path[] = "/tmp/lbc_in_XXXXXX";
  char err_path[] = "/tmp/lbc_err_XXXXXX";
  const int in_fd = mkstemp(in_path);
  const int err_fd = mkstemp(err_path);
  EXPECT_GE(in_fd, 0);
  EXPECT_GE(err_fd, 0);
  close(err_fd);
  EXPECT_EQ(write(in_fd, input.data(), input.size()), static_cast<ssize_t>(input.size()));
  close(in_fd);
  const std::string cmd = std::string("'") + LIQUID_BRIDGE_CALC + "' " + args + " < " +
                          in_path + " 2> " + err_path;
  CalcRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  if (pipe) {
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
    const int status = pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  r.err = read_file(err_path);
  unlink(in_path);
  unlink(err_path);
  return r;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) parts.push_back(part);
  return parts;
}

/// The output table: one map column -> text per data row.
std::vector<std::map<std::string, std::string>> parse_table(const std::string& out) {
  const auto lines = split(out, '\n');
  std::vector<std::map<std::string, std::string>> rows;
  if (lines.empty()) return rows;
  const auto header = split(lines[0], '\t');
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto cells = split(lines[i], '\t');
    EXPECT_EQ(cells.size(), header.size()) << "output line " << i + 1;
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header.size() && c < cells.size(); ++c)
      row[header[c]] = cells[c];
    rows.push_back(row);
  }
  return rows;
}

double num(const std::map<std::string, std::string>& row, const std::string& col) {
  const auto it = row.find(col);
  EXPECT_NE(it, row.end()) << "no column " << col;
  return it == row.end() ? NAN : std::strtod(it->second.c_str(), nullptr);
}

const char* kHeader = "R1 R2 volume separation theta_deg gamma\n";
const char* kOutputHeader =
    "R1\tR2\tvolume\tseparation\ttheta_deg\tgamma\tforce_willett\t"
    "force_willett_simple\tforce_laplace\tpressure_laplace\trupture_distance";

// ---------------------------------------------------------------- values

// doc/physics.md section 1: R = 0.85 mm, gamma = 0.05, theta = 0, V = 1e-10.
TEST(Calculator, DimensionalReferenceRow) {
  const std::string input = std::string(kHeader) +
                            "0.85e-3 0.85e-3 1e-10 8.5e-6 0 0.05\n"
                            "0.85e-3\t0.85e-3\t1e-10\t4.25e-5\t0\t0.05\n"
                            "0.85e-3 0.85e-3 1e-10 8.5e-5 0 0.05\n"
                            "0.85e-3  0.85e-3   1e-10 1.7e-4 0 0.05\n";
  const CalcRun r = run_calc(input);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(split(r.out, '\n').at(0), kOutputHeader);
  const auto rows = parse_table(r.out);
  ASSERT_EQ(rows.size(), 4u);
  const double forces[4] = {2.00457e-4, 1.86285e-4, 1.65529e-4, 1.27618e-4};
  const char* gaps[4] = {"8.5e-6", "4.25e-5", "8.5e-5", "1.7e-4"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(rows[i].at("separation"), gaps[i]);  // input echoed verbatim
    EXPECT_EQ(rows[i].at("R1"), "0.85e-3");
    EXPECT_NEAR(num(rows[i], "force_willett"), forces[i], 0.5e-9) << "row " << i;
    // Lian's default rupture distance V^(1/3).
    EXPECT_NEAR(num(rows[i], "rupture_distance"), 4.641588834e-4, 1e-13);
    EXPECT_GT(num(rows[i], "force_willett_simple"), 0.0);
    EXPECT_GT(num(rows[i], "force_laplace"), 0.0);
    EXPECT_LT(num(rows[i], "pressure_laplace"), 0.0);  // suction
  }
}

// The V* = 0.01 table rows, scaled to R = 2 mm, gamma = 0.072 N/m
// (V = 8e-11 m^3); the sphere pair 1.5 mm / 3 mm has the same R = 2 mm.
TEST(Calculator, DimensionlessRowsScaled) {
  const double R = 2e-3, gamma = 0.072, scale = 2.0 * M_PI * R * gamma;
  const double s_over_R[4] = {0.0, 0.01, 0.05, 0.1};
  const double full[4] = {0.8715, 0.8073, 0.4710, 0.2532};
  const double simple[4] = {1.000, 0.8850, 0.4651, 0.2198};
  const double full20[4] = {0.8031, 0.7505, 0.4438, 0.2436};
  std::string input = kHeader;
  for (const char* radii : {"2e-3 2e-3", "1.5e-3 3e-3", "3e-3 1.5e-3"})
    for (const char* theta : {"0", "20"})
      for (double g : s_over_R) {
        char line[160];
        std::snprintf(line, sizeof line, "%s 8e-11 %.17g %s 0.072\n", radii, g * R, theta);
        input += line;
      }
  const CalcRun r = run_calc(input);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = parse_table(r.out);
  ASSERT_EQ(rows.size(), 24u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const int i = k % 4;
    const bool theta20 = (k / 4) % 2 == 1;
    const double fstar = num(rows[k], "force_willett") / scale;
    EXPECT_NEAR(fstar, theta20 ? full20[i] : full[i], 0.5e-4) << "row " << k;
    if (!theta20) {
      EXPECT_NEAR(num(rows[k], "force_willett_simple") / scale, simple[i],
                  i == 0 ? 0.5e-3 : 0.5e-4)
          << "row " << k;
    }
  }
}

TEST(Calculator, ZeroForceAtAndBeyondRupture) {
  // theta = 0, V = 1e-12: Lian s_c = 1e-4 m.
  const std::string input = std::string(kHeader) +
                            "1e-3 1e-3 1e-12 1e-4 0 0.05\n"
                            "1e-3 1e-3 1e-12 5e-4 0 0.05\n"
                            "1e-3 1e-3 1e-12 0.99e-4 0 0.05\n"
                            "1e-3 1e-3 0 1e-6 0 0.05\n";
  const CalcRun r = run_calc(input);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = parse_table(r.out);
  ASSERT_EQ(rows.size(), 4u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(num(rows[i], "rupture_distance"), 1e-4, 1e-15);
    EXPECT_EQ(num(rows[i], "force_willett"), 0.0);
    EXPECT_EQ(num(rows[i], "force_willett_simple"), 0.0);
  }
  // 5 s_c: far beyond any Young-Laplace solution too.
  EXPECT_EQ(num(rows[1], "force_laplace"), 0.0);
  EXPECT_EQ(num(rows[1], "pressure_laplace"), 0.0);
  EXPECT_GT(num(rows[2], "force_willett"), 0.0);
  EXPECT_GT(num(rows[2], "force_willett_simple"), 0.0);
  // No liquid: no bridge.
  for (const char* col : {"force_willett", "force_willett_simple", "force_laplace",
                          "pressure_laplace", "rupture_distance"})
    EXPECT_EQ(num(rows[3], col), 0.0) << col;
}

TEST(Calculator, RuptureWillettOption) {
  // R = 1 mm, V* = 0.01: s_c = 2.200850578e-4 m (Willett eq. 15), vs Lian's
  // V^(1/3) = 2.15443469e-4 m; the gap 2.18e-4 lies between.
  const std::string input = std::string(kHeader) + "1e-3 1e-3 1e-11 2.18e-4 0 0.05\n";
  for (const char* args : {"--rupture willett", "--rupture=willett"}) {
    const CalcRun r = run_calc(input, args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rows = parse_table(r.out);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_NEAR(num(rows[0], "rupture_distance"), 2.200850578e-4, 1e-13) << args;
    EXPECT_GT(num(rows[0], "force_willett"), 0.0) << args;
  }
  const CalcRun lian = run_calc(input, "--rupture lian");
  ASSERT_EQ(lian.exit_code, 0) << lian.err;
  const auto rows = parse_table(lian.out);
  EXPECT_NEAR(num(rows.at(0), "rupture_distance"), 2.15443469e-4, 1e-12);
  EXPECT_EQ(num(rows.at(0), "force_willett"), 0.0);
  EXPECT_EQ(run_calc(input).out, lian.out);  // Lian is the default
}

TEST(Calculator, LaplaceColumnsNearWillettAtContact) {
  // doc/physics.md section 2: at small V the Young-Laplace contact force
  // approaches the Willett fit; allow the fit's few-per-cent accuracy.
  const std::string input = std::string(kHeader) + "1e-3 1e-3 1e-11 0 0 0.05\n";
  const CalcRun r = run_calc(input);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = parse_table(r.out);
  ASSERT_EQ(rows.size(), 1u);
  const double fw = num(rows[0], "force_willett");
  EXPECT_NEAR(num(rows[0], "force_laplace"), fw, 0.05 * fw);
  EXPECT_LT(num(rows[0], "pressure_laplace"), 0.0);
}

TEST(Calculator, SkipsBlankAndCommentLinesAndAcceptsCRLF) {
  const std::string input =
      "# a comment before the header\n\n"
      "R1\tR2 volume\tseparation theta_deg gamma\r\n"
      "   \n"
      "  # indented comment\n"
      "0.85e-3 0.85e-3 1e-10 8.5e-6 0 0.05\r\n"
      "\t\n";
  const CalcRun r = run_calc(input);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = parse_table(r.out);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].at("gamma"), "0.05");
  EXPECT_NEAR(num(rows[0], "force_willett"), 2.00457e-4, 0.5e-9);
}

TEST(Calculator, WarnsOutsideTheLaplaceTableRange) {
  // V/R^3 = 1 (> 0.3) and R2/R1 = 4 (> 3): warnings naming the line, exit 0.
  const std::string input = std::string(kHeader) + "1e-3 1e-3 1e-9 0 0 0.05\n" +
                            "1e-3 4e-3 1e-12 0 0 0.05\n" + "1e-3 1e-3 1e-11 0 0 0.05\n";
  const CalcRun r = run_calc(input);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(parse_table(r.out).size(), 3u);
  EXPECT_NE(r.err.find("liquid-bridge-calc: line 2: warning: V/R^3"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("liquid-bridge-calc: line 3: warning: radius ratio"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("line 4"), std::string::npos) << r.err;
}

TEST(Calculator, HeaderOnlyGivesHeaderOnly) {
  const CalcRun r = run_calc(kHeader);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, std::string(kOutputHeader) + "\n");
}

TEST(Calculator, HelpExitsZero) {
  for (const char* flag : {"--help", "-h"}) {
    const CalcRun r = run_calc("", flag);
    EXPECT_EQ(r.exit_code, 0) << flag;
    EXPECT_NE(r.out.find("R1 R2 volume separation theta_deg gamma"), std::string::npos);
    EXPECT_NE(r.out.find("rupture_distance"), std::string::npos);
    EXPECT_NE(r.out.find("--rupture"), std::string::npos);
  }
}

// ---------------------------------------------------------------- errors

/// Expects exit code 1 and "liquid-bridge-calc: line N: ..." containing `what`.
void expect_line_error(const std::string& body, int line, const std::string& what) {
  const CalcRun r = run_calc(body);
  EXPECT_EQ(r.exit_code, 1) << body;
  const std::string prefix = "liquid-bridge-calc: line " + std::to_string(line) + ": ";
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << "stderr: " << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << "stderr: " << r.err;
}

const char* kGood = "1e-3 1e-3 1e-11 1e-5 0 0.05\n";

TEST(CalculatorErrors, NonNumeric) {
  expect_line_error(std::string(kHeader) + kGood + "1e-3 1e-3 abc 1e-5 0 0.05\n", 3,
                    "volume 'abc' is not a number");
  expect_line_error(std::string(kHeader) + "1e-3 1e-3 1e-11 1e-5x 0 0.05\n", 2,
                    "separation '1e-5x'");
  expect_line_error(std::string(kHeader) + "1e-3 1e-3 1e-11 nan 0 0.05\n", 2,
                    "not a finite number");
}

TEST(CalculatorErrors, LineNumbersCountCommentsAndBlankLines) {
  expect_line_error("# c\n\n" + std::string(kHeader) + "# c\n\n" + kGood + "x 1 1 1 1 1\n",
                    7, "R1 'x'");
}

TEST(CalculatorErrors, NegativeVolume) {
  expect_line_error(std::string(kHeader) + "1e-3 1e-3 -1e-11 1e-5 0 0.05\n", 2, "volume");
}

TEST(CalculatorErrors, NegativeRadius) {
  expect_line_error(std::string(kHeader) + "-1e-3 1e-3 1e-11 1e-5 0 0.05\n", 2, "R1");
  expect_line_error(std::string(kHeader) + kGood + "1e-3 -1e-3 1e-11 1e-5 0 0.05\n", 3,
                    "R2");
  expect_line_error(std::string(kHeader) + "0 1e-3 1e-11 1e-5 0 0.05\n", 2, "R1");
}

TEST(CalculatorErrors, ThetaOutsideRange) {
  expect_line_error(std::string(kHeader) + "1e-3 1e-3 1e-11 1e-5 90 0.05\n", 2, "theta_deg");
  expect_line_error(std::string(kHeader) + "1e-3 1e-3 1e-11 1e-5 -1 0.05\n", 2, "theta_deg");
  expect_line_error(std::string(kHeader) + "1e-3 1e-3 1e-11 1e-5 120 0.05\n", 2, "theta_deg");
}

TEST(CalculatorErrors, NonPositiveSurfaceTension) {
  expect_line_error(std::string(kHeader) + "1e-3 1e-3 1e-11 1e-5 0 -0.05\n", 2, "gamma");
}

TEST(CalculatorErrors, WrongColumnCount) {
  expect_line_error(std::string(kHeader) + "1e-3 1e-3 1e-11 1e-5 0\n", 2, "expected 6 columns");
  expect_line_error(std::string(kHeader) + "1e-3 1e-3 1e-11 1e-5 0 0.05 7\n", 2,
                    "expected 6 columns");
}

TEST(CalculatorErrors, WrongHeader) {
  expect_line_error("R1 R2 V separation theta_deg gamma\n" + std::string(kGood), 1,
                    "header");
  expect_line_error("R1 R2 volume separation theta gamma\n", 1, "header");
  // A data row where the header should be.
  expect_line_error("# data without header\n" + std::string(kGood), 2, "header");
}

TEST(CalculatorErrors, EmptyInput) {
  const CalcRun r = run_calc("# nothing\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no header"), std::string::npos) << r.err;
}

TEST(CalculatorErrors, RowsBeforeABadRowAreWritten) {
  const CalcRun r = run_calc(std::string(kHeader) + kGood + "bad\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(parse_table(r.out).size(), 1u);
}

TEST(CalculatorErrors, UsageErrorsExitTwo) {
  for (const char* args : {"--bogus", "--rupture", "--rupture laplace", "extra"}) {
    const CalcRun r = run_calc(kHeader, args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.err.rfind("liquid-bridge-calc: ", 0), 0u) << r.err;
  }
}

}  // namespace
