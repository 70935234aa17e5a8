#include <ahqp/analysis/run_log.hpp>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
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

RunLogWriter::RunLogWriter(const std::filesystem::path& file, int num_joints)
    : file_(file), n_(num_joints) {
  out_ = std::fopen(file.c_str(), "w");
  if (!out_) {
    throw RunLogError(file.string() + ": cannot open for writing (" + std::strerror(errno) + ")");
  }
  problem_.reserve(256);
  const std::vector<std::string> columns = run_log_columns(n_);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    std::fprintf(out_, "%s%s", i ? "," : "", columns[i].c_str());
  }
  std::fputc('\n', out_);
}

RunLogWriter::~RunLogWriter() {
  if (out_) std::fclose(out_);
}

void RunLogWriter::write(const RunLogSample& s) {
  if (failed_ || !out_) return;
  const int n = n_;
  if (s.q.size() != n || s.dq.size() != n || s.q_d.size() != n || s.dq_d.size() != n ||
      s.tau.size() != n) {
    failed_ = true;
    problem_ = "a sample does not have the log's joint count";
    return;
  }
  int status = std::fprintf(out_, "%.15g,%s", s.t, s.behaviour.c_str());
  const auto put = [&](double v) {
    if (status >= 0) status = std::fprintf(out_, ",%.15g", v);
  };
  for (const Eigen::VectorXd* v : {&s.q, &s.dq, &s.q_d, &s.dq_d, &s.tau}) {
    for (int i = 0; i < n; ++i) put((*v)[i]);
  }
  for (int i = 0; i < 7; ++i) put(s.x_a[i]);
  for (int i = 0; i < 7; ++i) put(s.x_d[i]);
  for (int i = 0; i < 6; ++i) put(s.xdot_d[i]);
  for (int i = 0; i < 3; ++i) put(s.f_h[i]);
  put(s.solve_us);
  if (status >= 0) status = std::fprintf(out_, ",%s\n", s.status.c_str());
  if (status < 0 || std::ferror(out_)) {
    failed_ = true;
    problem_ = std::strerror(errno);
    return;
  }
  ++rows_;
}

void RunLogWriter::close() {
  if (!out_) {
    if (failed_) throw RunLogError(file_.string() + ": write error (" + problem_ + ")");
    return;
  }
  // A full disk shows at the latest when the buffer is flushed and the file closed.
  if (!failed_ && (std::fflush(out_) != 0 || std::ferror(out_))) {
    failed_ = true;
    problem_ = std::strerror(errno);
  }
  if (std::fclose(out_) != 0 && !failed_) {
    failed_ = true;
    problem_ = std::strerror(errno);
  }
  out_ = nullptr;
  if (failed_) {
    throw RunLogError(file_.string() + ": write error (" + problem_ + "): the file is incomplete");
  }
}

void write_run_log(const RunLog& log, const std::filesystem::path& file) {
  RunLogWriter writer(file, log.num_joints);
  for (const RunLogSample& s : log.samples) {
    writer.write(s);
    if (writer.failed()) break;
  }
  writer.close();
}

double check_time_column(const RunLog& log, const std::filesystem::path& file, double dt,
                         double tolerance) {
  const std::size_t rows = log.samples.size();
  // Data row k (0-based) is line k + 2 of a file without blank lines.
  const auto where = [&](std::size_t k) {
    return file.string() + ": line " + std::to_string(k + 2) + " (row " + std::to_string(k + 1) +
           ")";
  };
  const auto text = [](double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.15g", v);
    return std::string(buffer);
  };
  if (rows == 0) throw RunLogError(file.string() + ": no data rows (a header only)");
  for (std::size_t k = 0; k < rows; ++k) {
    if (!std::isfinite(log.samples[k].t)) {
      throw RunLogError(where(k) + ": column 't': expected a finite time, got " +
                        text(log.samples[k].t));
    }
  }
  if (log.samples[0].t < 0.0) {
    throw RunLogError(where(0) + ": column 't': expected a time >= 0, got " +
                      text(log.samples[0].t));
  }
  if (rows == 1) return dt;
  if (!(dt > 0.0)) {
    std::vector<double> steps(rows - 1);
    for (std::size_t k = 1; k < rows; ++k) steps[k - 1] = log.samples[k].t - log.samples[k - 1].t;
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2),
                     steps.end());
    dt = steps[steps.size() / 2];
    if (!(dt > 0.0)) {
      throw RunLogError(file.string() + ": column 't': the time does not advance (median step " +
                        text(dt) + " s)");
    }
  }
  for (std::size_t k = 1; k < rows; ++k) {
    const double step = log.samples[k].t - log.samples[k - 1].t;
    // Each t is k Δt printed with 15 digits: its rounding is far below the tolerance.
    if (!(std::abs(step - dt) <= tolerance * dt)) {
      throw RunLogError(
          where(k) + ": column 't': expected " + text(log.samples[k - 1].t + dt) +
          " (the previous row's " + text(log.samples[k - 1].t) + " + the period " + text(dt) +
          " s), got " + text(log.samples[k].t) +
          (step <= 0.0 ? ": the time goes back or repeats" : ": a step of " + text(step) + " s"));
    }
  }
  return dt;
}

RunLog read_run_log(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw RunLogError(file.string() + ": cannot open (no such file or not readable)");
  std::string line;
  if (!std::getline(in, line))
    throw RunLogError(file.string() + ": line 1: empty file, expected a header");
  const std::vector<std::string> header = split_csv_line(line);
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < header.size(); ++i) {
    // A second column of one name would silently replace the first (a log could carry its own
    // zeros beside the torques the run commanded): refused.
    const auto [it, added] = index.emplace(header[i], static_cast<int>(i));
    if (!added) {
      throw RunLogError(file.string() + ": line 1: column '" + header[i] + "' appears twice (" +
                        std::to_string(it->second + 1) + " and " + std::to_string(i + 1) + ")");
    }
  }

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
