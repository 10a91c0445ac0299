#include "core/csv.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/diagnostic.h"

namespace aotrack::core {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (is_blank(s.front()) || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (is_blank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string quote_for_message(std::string_view field) {
  constexpr std::size_t kMax = 40;
  std::string s(field.substr(0, kMax));
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  }
  if (field.size() > kMax) s += "...";
  return "'" + s + "'";
}

}  // namespace

Result<CsvReader> CsvReader::open(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file.string() + ": cannot open for reading"};
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Error{file.string() + ": read error"};
  return CsvReader(ss.str(), file.string());
}

CsvReader CsvReader::from_string(std::string text, std::string name) {
  return CsvReader(std::move(text), std::move(name));
}

bool CsvReader::at_end() {
  // Skip blank and comment lines without consuming a data row.
  while (pos_ < text_.size()) {
    std::size_t p = pos_;
    while (p < text_.size() && (is_blank(text_[p]) || text_[p] == '\r')) ++p;
    if (p >= text_.size()) {
      pos_ = p;
      return true;
    }
    if (text_[p] == '\n') {
      pos_ = p + 1;
      ++line_;
      continue;
    }
    if (text_[p] == '#') {
      const std::size_t nl = text_.find('\n', p);
      if (nl == std::string::npos) {
        pos_ = text_.size();
        return true;
      }
      pos_ = nl + 1;
      ++line_;
      continue;
    }
    return false;
  }
  return true;
}

std::optional<CsvRow> CsvReader::next() {
  if (at_end()) return std::nullopt;
  CsvRow row;
  row.line = line_;
  std::string field;
  bool in_quotes = false;
  bool was_quoted = false;
  auto finish_field = [&]() {
    row.fields.push_back(was_quoted ? field : std::string(trim(field)));
    field.clear();
    was_quoted = false;
  };
  while (pos_ < text_.size()) {
    const char c = text_[pos_++];
    if (in_quotes) {
      if (c == '"') {
        if (pos_ < text_.size() && text_[pos_] == '"') {
          field.push_back('"');
          ++pos_;
        } else {
          in_quotes = false;
        }
      } else {
        if (c == '\n') ++line_;
        field.push_back(c);
      }
      continue;
    }
    if (c == '"' && trim(field).empty()) {
      field.clear();
      in_quotes = true;
      was_quoted = true;
    } else if (c == ',') {
      finish_field();
    } else if (c == '\n') {
      ++line_;
      finish_field();
      return row;
    } else if (was_quoted) {
      // Characters after a closing quote: keep only blanks out, the rest is appended (lenient).
      if (!is_blank(c) && c != '\r') field.push_back(c);
    } else {
      field.push_back(c);
    }
  }
  // End of input without a newline.
  finish_field();
  row.unterminated = true;
  return row;
}

Result<double> parse_csv_double(std::string_view field, std::string_view column) {
  const std::string_view s = trim(field);
  if (s.empty()) return Error{"column '" + std::string(column) + "': empty, expected a number"};
  // from_chars accepts "nan"/"inf" and hex only with the right flags; we also require the text
  // to be plain decimal so that "nan" and "inf" are rejected explicitly.
  std::string_view body = s;
  if (body.front() == '+') body.remove_prefix(1);
  double v = 0.0;
  const char* first = body.data();
  const char* last = body.data() + body.size();
  if (body.empty() || !(std::isdigit(static_cast<unsigned char>(body.front())) ||
                        body.front() == '-' || body.front() == '.')) {
    return Error{"column '" + std::string(column) + "': expected a number, got " +
                 quote_for_message(s)};
  }
  auto [ptr, ec] = std::from_chars(first, last, v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    return Error{"column '" + std::string(column) + "': number out of range " +
                 quote_for_message(s)};
  }
  if (ec != std::errc() || ptr != last) {
    return Error{"column '" + std::string(column) + "': expected a number, got " +
                 quote_for_message(s)};
  }
  if (!std::isfinite(v)) {
    return Error{"column '" + std::string(column) + "': not a finite number " +
                 quote_for_message(s)};
  }
  return v;
}

Result<std::int64_t> parse_csv_int64(std::string_view field, std::string_view column) {
  const std::string_view s = trim(field);
  if (s.empty()) return Error{"column '" + std::string(column) + "': empty, expected an integer"};
  std::string_view body = s;
  if (body.front() == '+') body.remove_prefix(1);
  std::int64_t v = 0;
  const char* last = body.data() + body.size();
  auto [ptr, ec] = std::from_chars(body.data(), last, v, 10);
  if (ec == std::errc::result_out_of_range) {
    return Error{"column '" + std::string(column) + "': integer out of range " +
                 quote_for_message(s)};
  }
  if (ec != std::errc() || ptr != last || body.empty()) {
    return Error{"column '" + std::string(column) + "': expected an integer, got " +
                 quote_for_message(s)};
  }
  return v;
}

CsvHeader::CsvHeader(const CsvRow& row) : names_(row.fields), line_(row.line) {}

std::optional<std::size_t> CsvHeader::find(std::string_view column) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == column) return i;
  }
  return std::nullopt;
}

std::string format_csv_double(double v) {
  if (!std::isfinite(v)) return {};
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  if (ec != std::errc()) return {};
  return std::string(buf, ptr);
}

std::string format_csv_double(double v, int decimals) {
  if (!std::isfinite(v)) return {};
  if (decimals < 0) decimals = 0;
  if (decimals > 15) decimals = 15;
  const double scale = std::pow(10.0, decimals);
  double r = std::round(v * scale) / scale;
  // Values too large for the scaling (|v| * scale beyond 2^53) are kept as they are.
  if (!std::isfinite(r) || std::abs(v) * scale > 9.0e15) r = v;
  if (r == 0.0) r = 0.0;  // no "-0"
  return format_csv_double(r);
}

Result<CsvWriter> CsvWriter::create(const std::filesystem::path& file) {
  CsvWriter w;
  w.path_ = file;
  w.f_ = std::fopen(file.c_str(), "wb");
  if (!w.f_) return Error{file.string() + ": cannot open for writing"};
  return w;
}

CsvWriter::CsvWriter(CsvWriter&& o) noexcept
    : path_(std::move(o.path_)), f_(o.f_), first_in_row_(o.first_in_row_), failed_(o.failed_) {
  o.f_ = nullptr;
}

CsvWriter& CsvWriter::operator=(CsvWriter&& o) noexcept {
  if (this != &o) {
    if (f_) std::fclose(f_);
    path_ = std::move(o.path_);
    f_ = o.f_;
    first_in_row_ = o.first_in_row_;
    failed_ = o.failed_;
    o.f_ = nullptr;
  }
  return *this;
}

CsvWriter::~CsvWriter() {
  if (f_) std::fclose(f_);
}

void CsvWriter::field(std::string_view text) {
  if (!f_) return;
  if (!first_in_row_) failed_ |= std::fputc(',', f_) == EOF;
  first_in_row_ = false;
  const bool needs_quotes = text.find_first_of(",\"\n\r#") != std::string_view::npos ||
                            (!text.empty() && (is_blank(text.front()) || is_blank(text.back())));
  if (!needs_quotes) {
    if (!text.empty()) failed_ |= std::fwrite(text.data(), 1, text.size(), f_) != text.size();
    return;
  }
  std::string q = "\"";
  for (char c : text) {
    if (c == '"')
      q += "\"\"";
    else
      q.push_back(c);
  }
  q += '"';
  failed_ |= std::fwrite(q.data(), 1, q.size(), f_) != q.size();
}

void CsvWriter::field(double v) { field(std::string_view(format_csv_double(v))); }

void CsvWriter::field(double v, int decimals) {
  field(std::string_view(format_csv_double(v, decimals)));
}

void CsvWriter::field(std::int64_t v) { field(std::string_view(std::to_string(v))); }

void CsvWriter::end_row() {
  if (!f_) return;
  failed_ |= std::fputc('\n', f_) == EOF;
  first_in_row_ = true;
}

Status CsvWriter::close() {
  if (!f_) return ok_status();
  const bool flush_failed = std::fflush(f_) != 0;
  const bool close_failed = std::fclose(f_) != 0;
  f_ = nullptr;
  if (failed_ || flush_failed || close_failed) return Error{path_.string() + ": write error"};
  return ok_status();
}

}  // namespace aotrack::core
