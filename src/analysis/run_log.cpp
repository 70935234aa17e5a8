#include <ahqp/analysis/run_log.hpp>

#include <charconv>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

namespace ahqp::analysis {

namespace {

const char* const kPoseSuffixes[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
const char* const kForceSuffixes[3] = {"x", "y", "z"};

void append_indexed(std::vector<std::string>& columns, const std::string& prefix, int count) {
  for (int i = 1; i <= count; ++i) columns.push_back(prefix + std::to_string(i));
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  for (char c : line) {
    if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field.push_back(c);
    }
  }
  fields.push_back(field);
  return fields;
}

}  // namespace

std::vector<std::string> run_log_columns(int num_joints) {
  std::vector<std::string> columns = {"t", "behaviour"};
  append_indexed(columns, "q_", num_joints);
  append_indexed(columns, "dq_", num_joints);
  append_indexed(columns, "q_d_", num_joints);
  append_indexed(columns, "dq_d_", num_joints);
  append_indexed(columns, "tau_", num_joints);
  for (const char* prefix : {"x_a_", "x_d_"}) {
    for (const char* suffix : kPoseSuffixes) columns.push_back(std::string(prefix) + suffix);
  }
  append_indexed(columns, "xdot_d_", 6);
  for (const char* suffix : kForceSuffixes) columns.push_back(std::string("f_h_") + suffix);
  columns.push_back("solve_us");
  columns.push_back("status");
  return columns;
}

void write_run_log(const RunLog& log, const std::filesystem::path& file) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::fopen(file.c_str(), "w"), &std::fclose);
  if (!out) throw RunLogError(file.string() + ": cannot open for writing");
  const std::vector<std::string> columns = run_log_columns(log.num_joints);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    std::fprintf(out.get(), "%s%s", i ? "," : "", columns[i].c_str());
  }
  std::fputc('\n', out.get());
  const int n = log.num_joints;
  auto put = [&](double v) { std::fprintf(out.get(), ",%.15g", v); };
  for (const RunLogSample& s : log.samples) {
    if (s.q.size() != n || s.dq.size() != n || s.q_d.size() != n || s.dq_d.size() != n ||
        s.tau.size() != n) {
      throw RunLogError(file.string() + ": a sample at t = " + std::to_string(s.t) +
                        " does not have " + std::to_string(n) + " joints");
    }
    std::fprintf(out.get(), "%.15g,%s", s.t, s.behaviour.c_str());
    for (const Eigen::VectorXd* v : {&s.q, &s.dq, &s.q_d, &s.dq_d, &s.tau}) {
      for (int i = 0; i < n; ++i) put((*v)[i]);
    }
    for (int i = 0; i < 7; ++i) put(s.x_a[i]);
    for (int i = 0; i < 7; ++i) put(s.x_d[i]);
    for (int i = 0; i < 6; ++i) put(s.xdot_d[i]);
    for (int i = 0; i < 3; ++i) put(s.f_h[i]);
    put(s.solve_us);
    std::fprintf(out.get(), ",%s\n", s.status.c_str());
  }
  if (std::ferror(out.get())) throw RunLogError(file.string() + ": write error");
}

RunLog read_run_log(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw RunLogError(file.string() + ": cannot open (no such file or not readable)");
  std::string line;
  if (!std::getline(in, line))
    throw RunLogError(file.string() + ": line 1: empty file, expected a header");
  const std::vector<std::string> header = split_csv_line(line);
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < header.size(); ++i) index[header[i]] = static_cast<int>(i);

  RunLog log;
  while (index.count("q_" + std::to_string(log.num_joints + 1))) ++log.num_joints;
  if (log.num_joints == 0)
    throw RunLogError(file.string() + ": line 1: no q_1 column in the header");
  std::vector<int> where;
  for (const std::string& name : run_log_columns(log.num_joints)) {
    auto it = index.find(name);
    if (it == index.end()) {
      throw RunLogError(file.string() + ": line 1: missing column '" + name + "'");
    }
    where.push_back(it->second);
  }

  const int n = log.num_joints;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> fields = split_csv_line(line);
    if (fields.size() != header.size()) {
      throw RunLogError(file.string() + ": line " + std::to_string(line_number) + ": " +
                        std::to_string(fields.size()) + " fields, the header has " +
                        std::to_string(header.size()));
    }
    std::size_t c = 0;  // position in run_log_columns order
    auto number = [&]() {
      const int col = where[c++];
      const std::string& text = fields[static_cast<std::size_t>(col)];
      double value = 0.0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (ec != std::errc() || end != text.data() + text.size()) {
        throw RunLogError(file.string() + ": line " + std::to_string(line_number) + ": column '" +
                          header[static_cast<std::size_t>(col)] + "': expected a number, got '" +
                          text + "'");
      }
      return value;
    };
    auto text = [&]() { return fields[static_cast<std::size_t>(where[c++])]; };
    RunLogSample s;
    s.t = number();
    s.behaviour = text();
    for (Eigen::VectorXd* v : {&s.q, &s.dq, &s.q_d, &s.dq_d, &s.tau}) {
      v->resize(n);
      for (int i = 0; i < n; ++i) (*v)[i] = number();
    }
    for (int i = 0; i < 7; ++i) s.x_a[i] = number();
    for (int i = 0; i < 7; ++i) s.x_d[i] = number();
    for (int i = 0; i < 6; ++i) s.xdot_d[i] = number();
    for (int i = 0; i < 3; ++i) s.f_h[i] = number();
    s.solve_us = number();
    s.status = text();
    log.samples.push_back(std::move(s));
  }
  return log;
}

}  // namespace ahqp::analysis
