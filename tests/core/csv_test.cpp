#include "core/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace aotrack::core {
namespace {

TEST(CsvReader, SkipsAUtf8ByteOrderMark) {
  auto r = CsvReader::from_string("\xEF\xBB\xBFutc_ns,lat_deg\n1,2\n", "bom.csv");
  auto h = r.next();
  ASSERT_TRUE(h);
  EXPECT_EQ(h->line, 1);
  EXPECT_EQ(h->fields, (std::vector<std::string>{"utc_ns", "lat_deg"}));
  auto row = r.next();
  ASSERT_TRUE(row);
  EXPECT_EQ(row->line, 2);
}

TEST(CsvReader, SkipsCommentsAndBlankLinesKeepingLineNumbers) {
  auto r = CsvReader::from_string("# comment\n\n  a , b,c\r\n1,\"x,y\",  3 \n   # another\n4,5,6",
                                  "t.csv");
  auto h = r.next();
  ASSERT_TRUE(h);
  EXPECT_EQ(h->line, 3);
  EXPECT_EQ(h->fields, (std::vector<std::string>{"a", "b", "c"}));
  auto r1 = r.next();
  ASSERT_TRUE(r1);
  EXPECT_EQ(r1->line, 4);
  EXPECT_EQ(r1->fields, (std::vector<std::string>{"1", "x,y", "3"}));
  EXPECT_FALSE(r1->unterminated);
  auto r2 = r.next();
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->line, 6);
  EXPECT_TRUE(r2->unterminated);
  EXPECT_TRUE(r.at_end());
  EXPECT_FALSE(r.next());
}

TEST(CsvReader, QuotedFieldsWithEscapedQuotesAndNewlines) {
  auto r = CsvReader::from_string("\"a \"\"q\"\" b\",\"line1\nline2\"\nnext,row\n", "q.csv");
  auto a = r.next();
  ASSERT_TRUE(a);
  EXPECT_EQ(a->fields[0], "a \"q\" b");
  EXPECT_EQ(a->fields[1], "line1\nline2");
  auto b = r.next();
  ASSERT_TRUE(b);
  EXPECT_EQ(b->line, 3);  // the quoted newline counted
}

TEST(CsvReader, UnclosedQuoteEndsAsUnterminatedRow) {
  auto r = CsvReader::from_string("a,b\n1,\"open", "u.csv");
  r.next();
  auto row = r.next();
  ASSERT_TRUE(row);
  EXPECT_TRUE(row->unterminated);
  EXPECT_EQ(row->fields.size(), 2u);
}

TEST(ParseCsvDouble, AcceptsDecimalRejectsNanInfAndGarbage) {
  EXPECT_DOUBLE_EQ(*parse_csv_double(" 46.5 ", "lat_deg"), 46.5);
  EXPECT_DOUBLE_EQ(*parse_csv_double("-1e-3", "x"), -1e-3);
  EXPECT_DOUBLE_EQ(*parse_csv_double("+2", "x"), 2.0);
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "1.2.3", "12abc", "", "0x10", "1e999"}) {
    auto v = parse_csv_double(bad, "lat_deg");
    EXPECT_FALSE(v) << bad;
    if (!v) {
      EXPECT_NE(v.error().message.find("lat_deg"), std::string::npos) << bad;
    }
  }
}

TEST(ParseCsvInt64, RangeAndGarbage) {
  EXPECT_EQ(*parse_csv_int64("1661437648000000000", "utc_ns"), 1661437648000000000);
  EXPECT_EQ(*parse_csv_int64("-5", "x"), -5);
  EXPECT_FALSE(parse_csv_int64("1.5", "x"));
  EXPECT_FALSE(parse_csv_int64("99999999999999999999", "x"));
  EXPECT_FALSE(parse_csv_int64("", "x"));
}

TEST(FormatCsvDouble, ShortestRoundTripAndRounding) {
  for (double v : {0.1, 1.0 / 3.0, -123456.789, 6.02214076e23, 5e-324, 46.97186281234567}) {
    EXPECT_EQ(*parse_csv_double(format_csv_double(v), "x"), v);
  }
  EXPECT_EQ(format_csv_double(0.5999999999999881, 9), "0.6");
  EXPECT_EQ(format_csv_double(-0.0, 3), "0");
  EXPECT_EQ(format_csv_double(-1e-12, 6), "0");
  EXPECT_EQ(format_csv_double(std::nan(""), 3), "");
}

TEST(CsvWriter, QuotesWhatNeedsQuotingAndReadsBack) {
  const auto path = std::filesystem::path(::testing::TempDir()) / "csv_writer_test.csv";
  {
    auto w = CsvWriter::create(path);
    ASSERT_TRUE(w);
    w->field(std::string_view("plain"));
    w->field(std::string_view("with,comma"));
    w->field(std::string_view("with \"quote\""));
    w->field(std::string_view("#hash"));
    w->field(1.25);
    w->field(std::int64_t{-7});
    w->end_row();
    ASSERT_TRUE(w->close());
  }
  auto r = CsvReader::open(path);
  ASSERT_TRUE(r);
  auto row = r->next();
  ASSERT_TRUE(row);
  EXPECT_EQ(row->fields, (std::vector<std::string>{"plain", "with,comma", "with \"quote\"", "#hash",
                                                   "1.25", "-7"}));
}

TEST(CsvReader, MissingFileIsAnErrorNamingIt) {
  auto r = CsvReader::open("/nonexistent/dir/x.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("/nonexistent/dir/x.csv"), std::string::npos);
}

}  // namespace
}  // namespace aotrack::core
