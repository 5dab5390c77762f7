#include "silo/app/csv_writer.hpp"

#include <charconv>
#include <exception>
#include <fstream>
#include <iostream>
#include <set>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace silo::app {

namespace fs = std::filesystem;

struct CsvWriter::State {
  fs::path file;
  fs::path partial_file;
  std::ofstream out;
  std::vector<std::string> columns;
  std::size_t rows_written = 0;
  std::uint64_t bytes_written = 0;
  bool open = false;
  // Exceptions in flight when the file was opened: more of them in the destructor means the
  // writer dies during stack unwinding, i.e. the run failed and the series is incomplete.
  int uncaught_at_open = 0;
  std::string line;  // reused for every row
};

void check_column_name(const std::string& name) {
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (c == ',' || c == '"' || c == '#' || u <= ' ' || u == 0x7f)
      throw std::invalid_argument("CSV column name '" + name +
                                  "' holds a character a CSV header cannot hold (, \" # space)");
  }
  // A unit suffix: "time_s", "flow_rate_kg_s", "porosity_1". A '_' first or last is no suffix.
  const std::size_t underscore = name.rfind('_');
  if (underscore == std::string::npos || underscore == 0 || underscore + 1 == name.size())
    throw std::invalid_argument("CSV column name '" + name +
                                "' has no unit suffix; name it quantity_unit, e.g. time_s, "
                                "mass_kg, flow_rate_kg_s, or porosity_1 for a dimensionless one");
}

namespace {

void check_columns(const fs::path& file, const std::vector<std::string>& columns) {
  if (columns.empty()) throw std::invalid_argument("CSV file " + file.string() + " has no columns");
  std::set<std::string> seen;
  for (const std::string& name : columns) {
    check_column_name(name);
    if (!seen.insert(name).second)
      throw std::invalid_argument("CSV column name '" + name + "' appears twice in " + file.string());
  }
}

}  // namespace

CsvWriter CsvWriter::resume(fs::path file, std::vector<std::string> columns, std::uint64_t bytes,
                            std::size_t rows) {
  check_columns(file, columns);
  CsvWriter writer;
  writer.state_ = std::make_unique<State>();
  State& s = *writer.state_;
  s.file = std::move(file);
  s.partial_file = s.file;
  s.partial_file += ".partial";
  s.columns = std::move(columns);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(s.partial_file, ec);
  if (ec) throw std::runtime_error("cannot resume " + s.partial_file.string() + ": " + ec.message());
  if (size < bytes)
    throw std::runtime_error("cannot resume " + s.partial_file.string() + ": it holds " +
                             std::to_string(size) + " bytes, the checkpoint expects at least " +
                             std::to_string(bytes));
  fs::resize_file(s.partial_file, bytes, ec);  // drop the rows written after the checkpoint
  if (ec) throw std::runtime_error("cannot resume " + s.partial_file.string() + ": " + ec.message());
  s.out.open(s.partial_file, std::ios::out | std::ios::app | std::ios::binary);
  if (!s.out) throw std::runtime_error("cannot open " + s.partial_file.string() + " for writing");
  s.open = true;
  s.uncaught_at_open = std::uncaught_exceptions();
  s.rows_written = rows;
  s.bytes_written = bytes;
  return writer;
}

CsvWriter::CsvWriter(fs::path file, std::vector<std::string> columns,
                     const std::vector<std::string>& comments)
    : state_(std::make_unique<State>()) {
  check_columns(file, columns);

  State& s = *state_;
  s.file = std::move(file);
  s.partial_file = s.file;
  s.partial_file += ".partial";
  s.columns = std::move(columns);

  // Binary: '\n' line ends on every platform.
  s.out.open(s.partial_file, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!s.out) throw std::runtime_error("cannot open " + s.partial_file.string() + " for writing");
  s.open = true;
  s.uncaught_at_open = std::uncaught_exceptions();

  for (const std::string& comment : comments) {
    std::size_t begin = 0;
    while (true) {
      const std::size_t end = comment.find('\n', begin);
      std::string text = comment.substr(begin, end == std::string::npos ? end : end - begin);
      if (!text.empty() && text.back() == '\r') text.pop_back();
      s.out << (text.empty() ? "#" : "# ") << text << '\n';
      s.bytes_written += (text.empty() ? 1 : 2) + text.size() + 1;
      if (end == std::string::npos) break;
      begin = end + 1;
    }
  }
  for (std::size_t i = 0; i < s.columns.size(); ++i) {
    s.out << (i ? "," : "") << s.columns[i];
    s.bytes_written += (i ? 1 : 0) + s.columns[i].size();
  }
  s.out << '\n';
  ++s.bytes_written;
  if (!s.out) throw std::runtime_error("cannot write to " + s.partial_file.string());
}

CsvWriter::~CsvWriter() {
  if (!state_ || !state_->open) return;
  try {
    if (std::uncaught_exceptions() > state_->uncaught_at_open) {
      state_->out.close();  // keep FILE.partial: the run did not finish this series
      state_->open = false;
    } else {
      close();
    }
  } catch (const std::exception& e) {
    std::cerr << "silo: " << e.what() << '\n';
  }
}

CsvWriter::CsvWriter(CsvWriter&&) noexcept = default;

CsvWriter& CsvWriter::operator=(CsvWriter&& other) noexcept {
  if (this != &other) {
    CsvWriter closing(std::move(*this));  // closes this writer's file as it goes out of scope
    state_ = std::move(other.state_);
  }
  return *this;
}

void CsvWriter::add_row(std::initializer_list<double> values) { write_row(values.begin(), values.size()); }

void CsvWriter::add_row(const std::vector<double>& values) { write_row(values.data(), values.size()); }

void CsvWriter::write_row(const double* values, std::size_t count) {
  if (!is_open()) throw std::logic_error("CSV file is closed; cannot add a row");
  State& s = *state_;
  if (count != s.columns.size())
    throw std::invalid_argument("CSV row for " + s.file.string() + " has " + std::to_string(count) +
                                " values; the header has " + std::to_string(s.columns.size()) + " columns");
  // std::to_chars writes the shortest text that parses back to the same double (and "nan",
  // "inf", "-inf", which pandas and numpy read), whatever the global locale.
  s.line.clear();
  char buffer[32];
  for (std::size_t i = 0; i < count; ++i) {
    if (i) s.line += ',';
    const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, values[i]);
    s.line.append(buffer, r.ptr);
  }
  s.line += '\n';
  s.out.write(s.line.data(), static_cast<std::streamsize>(s.line.size()));
  if (!s.out) throw std::runtime_error("cannot write to " + s.partial_file.string());
  ++s.rows_written;
  s.bytes_written += s.line.size();
}

void CsvWriter::flush() {
  if (!is_open()) return;
  state_->out.flush();
  if (!state_->out) throw std::runtime_error("cannot write to " + state_->partial_file.string());
}

void CsvWriter::close() {
  if (!is_open()) return;
  State& s = *state_;
  s.open = false;
  s.out.close();
  if (!s.out) throw std::runtime_error("cannot write to " + s.partial_file.string());
  std::error_code ec;
  fs::rename(s.partial_file, s.file, ec);  // replaces an older FILE in one step
  if (ec)
    throw std::runtime_error("cannot rename " + s.partial_file.string() + " to " + s.file.string() + ": " +
                             ec.message());
}

void CsvWriter::abandon() {
  if (!is_open()) return;
  state_->open = false;
  state_->out.close();
  if (!state_->out) throw std::runtime_error("cannot write to " + state_->partial_file.string());
}

const fs::path& CsvWriter::file() const { return state_->file; }
const fs::path& CsvWriter::partial_file() const { return state_->partial_file; }
const std::vector<std::string>& CsvWriter::columns() const { return state_->columns; }
std::size_t CsvWriter::rows_written() const { return state_->rows_written; }
std::uint64_t CsvWriter::bytes_written() const { return state_->bytes_written; }
bool CsvWriter::is_open() const { return state_ && state_->open; }

}  // namespace silo::app
