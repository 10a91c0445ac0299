#pragma once
// A small CSV tokenizer and writer for the sequence files (timestamps.csv, nav.csv,
// attitude.csv, truth/*.csv) and for importers of foreign logs.
//
// Reading rules: fields separated by ',', surrounding spaces and tabs trimmed, a field may be
// double-quoted ("a,b" and "" inside quotes for a quote). Lines starting with '#' (after leading
// blanks) and blank lines are skipped. Line endings LF or CRLF. Every row keeps its 1-based line
// number so errors can name it. Not thread-safe; one reader per thread.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "core/status.h"

namespace aotrack::core {

struct CsvRow {
  int line = 0;                     // 1-based line number in the input
  std::vector<std::string> fields;  // trimmed, unquoted
  bool unterminated = false;        // the input ended inside this row without a newline
};

class CsvReader {
 public:
  // Reads the whole file into memory. Error names the file when it cannot be read.
  static Result<CsvReader> open(const std::filesystem::path& file);
  // Over text already in memory; `name` is used in messages.
  static CsvReader from_string(std::string text, std::string name);

  const std::string& name() const { return name_; }
  // The next non-comment, non-blank row; nullopt at the end. A quote left open at the end of the
  // input yields the rest as the last row with unterminated = true.
  std::optional<CsvRow> next();
  // True when the next() call would return nullopt (looks ahead without consuming).
  bool at_end();

 private:
  // A UTF-8 byte order mark at the start (spreadsheet exports write one) is skipped.
  CsvReader(std::string text, std::string name) : text_(std::move(text)), name_(std::move(name)) {
    if (text_.rfind("\xEF\xBB\xBF", 0) == 0) pos_ = 3;
  }
  std::string text_;
  std::string name_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

// Parsing one field. Messages name the column; callers prefix file and line.
// Finite decimal numbers only: "nan", "inf", hex and trailing characters are rejected.
Result<double> parse_csv_double(std::string_view field, std::string_view column);
Result<std::int64_t> parse_csv_int64(std::string_view field, std::string_view column);

// A header row: column name -> index. Names compared exactly after trimming.
class CsvHeader {
 public:
  CsvHeader() = default;
  explicit CsvHeader(const CsvRow& row);
  std::optional<std::size_t> find(std::string_view column) const;
  std::size_t size() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }
  int line() const { return line_; }

 private:
  std::vector<std::string> names_;
  int line_ = 0;
};

// Writes rows with '\n' endings; quotes fields that contain ',', '"', '#' or newlines. Numbers use
// the shortest text that reads back to the same double (std::to_chars), optionally after
// rounding to a fixed number of decimals (the sequence files use a resolution per column).
class CsvWriter {
 public:
  static Result<CsvWriter> create(const std::filesystem::path& file);
  CsvWriter(CsvWriter&&) noexcept;
  CsvWriter& operator=(CsvWriter&&) noexcept;
  ~CsvWriter();

  void field(std::string_view text);
  void field(double v);  // shortest round-trip text; NaN/inf are written as an empty field
  // Rounded to `decimals` places (0..15), then the shortest text of the rounded value
  // (0.6 stays "0.6", -0 becomes "0").
  void field(double v, int decimals);
  void field(std::int64_t v);
  void field(int v) { field(static_cast<std::int64_t>(v)); }
  void empty_field() { field(std::string_view{}); }
  template <typename T>
  void optional_field(const std::optional<T>& v) {
    if (v)
      field(*v);
    else
      empty_field();
  }
  void end_row();
  // Flushes and closes; reports a write error (disk full) with the file name.
  Status close();
  const std::filesystem::path& path() const { return path_; }

 private:
  CsvWriter() = default;
  std::filesystem::path path_;
  std::FILE* f_ = nullptr;
  bool first_in_row_ = true;
  bool failed_ = false;
};

// The shortest round-trip text of a double (no exponent for ordinary magnitudes).
std::string format_csv_double(double v);
// v rounded to `decimals` places, as text ("" for NaN/inf).
std::string format_csv_double(double v, int decimals);

}  // namespace aotrack::core
