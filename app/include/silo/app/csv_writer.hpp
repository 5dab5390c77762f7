// A time series as a CSV file that pandas, numpy and spreadsheets read directly:
//
//   # case: soy12_d40_reduced
//   # mass_kg: mass of the beans still in the silo
//   time_s,mass_kg,flow_rate_kg_s
//   0,1.234,0
//   0.01,1.2339,0.0123
//
// Every column name carries its unit as a suffix (`_s`, `_kg`, `_kg_s`, `_Pa`, `_1` for a
// dimensionless number, `_count`, ...). Values are written in the shortest form that reads back
// to the same double, independent of the locale.
//
// The rows go to NAME.partial, which close() renames to NAME: a run that is killed, or that
// fails with an exception, leaves NAME.partial and never a truncated file under the final name.
// pandas: pd.read_csv(NAME, comment="#")
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

namespace silo::app {

class CsvWriter {
public:
  /// Opens FILE.partial for writing and writes the comment lines (each prefixed with "# "; a
  /// comment holding newlines becomes several lines) followed by the header of column names.
  /// Throws std::invalid_argument for no columns, a repeated name, or a name without a unit
  /// suffix ("name_unit") or with characters a CSV header cannot hold (, " # whitespace);
  /// std::runtime_error when the file cannot be opened.
  CsvWriter(std::filesystem::path file, std::vector<std::string> columns,
            const std::vector<std::string>& comments = {});
  /// Continues the FILE.partial of an interrupted run: keeps its first `bytes` bytes (the header
  /// and `rows` rows, as bytes_written() and rows_written() were when the run's checkpoint was
  /// saved), drops what the run wrote after that, and appends. Throws std::runtime_error when
  /// FILE.partial is missing or shorter than `bytes`, std::invalid_argument for bad columns.
  static CsvWriter resume(std::filesystem::path file, std::vector<std::string> columns, std::uint64_t bytes,
                          std::size_t rows);
  /// Closes (see close()) unless the writer is destroyed while an exception unwinds the stack:
  /// then the rows are kept in FILE.partial, which marks the series as incomplete. Never throws;
  /// a failure to close is reported on stderr.
  ~CsvWriter();

  /// The moved-to writer owns the file; a moved-from one may only be destroyed or assigned to.
  /// Assigning closes the file the target had open.
  CsvWriter(CsvWriter&&) noexcept;
  CsvWriter& operator=(CsvWriter&&) noexcept;
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// One row, one value per column in the order of the header. Throws std::invalid_argument
  /// when the count differs from the number of columns, std::logic_error after close().
  void add_row(std::initializer_list<double> values);
  void add_row(const std::vector<double>& values);

  /// Pushes the rows written so far to the .partial file (for long runs that are watched).
  void flush();
  /// Flushes, closes and renames FILE.partial to FILE (replacing an older FILE). Throws
  /// std::runtime_error when writing or renaming failed. Calling it again does nothing.
  void close();
  /// Closes FILE.partial and leaves it under that name: the series is incomplete and goes on in
  /// a resumed run (resume()). Calling it again, or close() after it, does nothing.
  void abandon();

  const std::filesystem::path& file() const;          ///< the final name, FILE
  const std::filesystem::path& partial_file() const;  ///< FILE.partial, while open
  const std::vector<std::string>& columns() const;
  std::size_t rows_written() const;
  /// Bytes in the file so far, the header included (all of them on disk after flush()).
  std::uint64_t bytes_written() const;
  bool is_open() const;

private:
  CsvWriter() = default;
  void write_row(const double* values, std::size_t count);

  struct State;
  std::unique_ptr<State> state_;  // null after a move
};

/// Throws std::invalid_argument unless `name` is usable as a CSV column name with a unit suffix.
void check_column_name(const std::string& name);

}  // namespace silo::app
