#include "sequence/truth_boxes.h"

#include <cmath>

#include "core/csv.h"

namespace aotrack::sequence {

core::Result<std::vector<TruthBox>> read_box_labels(const std::filesystem::path& file) {
  auto reader = core::CsvReader::open(file);
  if (!reader) return reader.error();
  const auto header_row = reader->next();
  if (!header_row) return core::Error{file.string() + ": empty, expected a header row"};
  const core::CsvHeader header(*header_row);
  // Either format: frame_index/object_id/class or frame/label.
  const bool truth = header.find("frame_index").has_value();
  const char* frame_col = truth ? "frame_index" : "frame";
  const char* class_col = truth ? "class" : "label";
  std::vector<std::string> required = {frame_col, class_col, "x", "y", "width", "height"};
  if (truth) required.push_back("object_id");
  for (const auto& c : required) {
    if (!header.find(c)) {
      return core::Error{file.string() + ":" + std::to_string(header.line()) + ": no column '" + c +
                         "' (expected frame_index,object_id,class,x,y,width,height or "
                         "frame,label,x,y,width,height)"};
    }
  }
  std::vector<TruthBox> out;
  while (auto row = reader->next()) {
    const std::string where = file.string() + ":" + std::to_string(row->line);
    if (row->fields.size() != header.size()) {
      return core::Error{where + ": " + std::to_string(row->fields.size()) +
                         " fields, the header has " + std::to_string(header.size())};
    }
    auto field = [&](const char* c) -> const std::string& { return row->fields[*header.find(c)]; };
    TruthBox b;
    auto frame = core::parse_csv_int64(field(frame_col), frame_col);
    if (!frame) return core::Error{where + ": " + frame.error().message};
    if (*frame < 0) return core::Error{where + ": " + frame_col + " is negative"};
    b.frame_index = *frame;
    if (truth) {
      auto id = core::parse_csv_int64(field("object_id"), "object_id");
      if (!id) return core::Error{where + ": " + id.error().message};
      if (*id < 0 || *id > 1'000'000) return core::Error{where + ": object_id out of 0..1000000"};
      b.object_id = static_cast<int>(*id);
    }
    b.object_class = field(class_col);
    double* values[] = {&b.x, &b.y, &b.width, &b.height};
    const char* names[] = {"x", "y", "width", "height"};
    for (int k = 0; k < 4; ++k) {
      auto v = core::parse_csv_double(field(names[k]), names[k]);
      if (!v) return core::Error{where + ": " + v.error().message};
      *values[k] = *v;
    }
    if (!(b.width > 0.0) || !(b.height > 0.0)) {
      return core::Error{where + ": width and height must be > 0"};
    }
    out.push_back(std::move(b));
  }
  return out;
}

core::Status write_truth_boxes(const std::filesystem::path& file,
                               const std::vector<TruthBox>& boxes) {
  auto w = core::CsvWriter::create(file);
  if (!w) return w.error();
  for (const char* h : {"frame_index", "object_id", "class", "x", "y", "width", "height"}) {
    w->field(std::string_view(h));
  }
  w->end_row();
  for (const TruthBox& b : boxes) {
    w->field(b.frame_index);
    w->field(b.object_id);
    w->field(std::string_view(b.object_class));
    w->field(b.x, 2);
    w->field(b.y, 2);
    w->field(b.width, 2);
    w->field(b.height, 2);
    w->end_row();
  }
  return w->close();
}

}  // namespace aotrack::sequence
