#include "sequence/sequence_writer.h"

#include <optional>
#include <set>
#include <system_error>

#include "core/csv.h"
#include "sequence/frame_image.h"
#include "sequence/sequence_csv_rows.h"

namespace aotrack::sequence {

namespace fs = std::filesystem;

struct SequenceWriter::Impl {
  struct Camera {
    const core::CameraSpec* spec = nullptr;
    fs::path frames_dir;       // absolute (images) or the video's folder
    fs::path timestamps_file;  // absolute
    std::optional<core::CsvWriter> timestamps;
    std::int64_t last_index = -1;
    std::optional<core::UtcNs> last_t;
  };
  std::map<std::string, Camera> cameras;
  std::optional<core::CsvWriter> nav, att, ownship, intruders, flare, ghosts, visibility;
  std::set<std::string> sky_mask_dirs_made;
  bool sky_mask_written = false;
  std::optional<core::Error> first_error;

  core::Status note(core::Status s) {
    if (!s && !first_error) first_error = s.error();
    return s;
  }
};

namespace {

core::Status make_dirs(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) return core::Error{p.string() + ": cannot create directory (" + ec.message() + ")"};
  return core::ok_status();
}

// Opens a CSV lazily, writing its header on creation.
template <typename HeaderFn>
core::Result<core::CsvWriter*> lazy(std::optional<core::CsvWriter>& slot, const fs::path& file,
                                    HeaderFn header) {
  if (!slot) {
    auto d = make_dirs(file.parent_path());
    if (!d) return d.error();
    auto w = core::CsvWriter::create(file);
    if (!w) return w.error();
    slot.emplace(std::move(*w));
    header(*slot);
  }
  return &*slot;
}

}  // namespace

SequenceWriter::SequenceWriter(fs::path dir, SequenceDescription desc, WriterColumns columns)
    : dir_(std::move(dir)),
      desc_(std::move(desc)),
      columns_(columns),
      impl_(std::make_unique<Impl>()) {}

SequenceWriter::~SequenceWriter() { (void)close(); }

core::Result<std::unique_ptr<SequenceWriter>> SequenceWriter::create(
    const fs::path& dir, const SequenceDescription& desc, const WriterColumns& columns,
    bool overwrite) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec))
      return core::Error{dir.string() + ": exists and is not a directory"};
    if (!overwrite && !fs::is_empty(dir, ec)) {
      return core::Error{dir.string() +
                         ": directory is not empty (pass overwrite to replace files)"};
    }
  }
  std::set<std::string> ids;
  for (const auto& c : desc.cameras) {
    if (!core::valid_camera_id(c.id))
      return core::Error{"camera id '" + c.id + "': use [A-Za-z0-9_-]"};
    if (!ids.insert(c.id).second) return core::Error{"camera id '" + c.id + "' appears twice"};
    if (!c.frames) return core::Error{"camera '" + c.id + "': no frames location"};
    if (c.frames->path.empty()) return core::Error{"camera '" + c.id + "': empty frames path"};
    if (c.frames->kind == core::FramesKind::kImages && !valid_frame_pattern(c.frames->pattern)) {
      return core::Error{"camera '" + c.id + "': bad frame pattern '" + c.frames->pattern + "'"};
    }
  }
  auto s = make_dirs(dir);
  if (!s) return s.error();
  std::unique_ptr<SequenceWriter> w(new SequenceWriter(dir, desc, columns));
  for (const auto& c : w->desc_.cameras) {
    Impl::Camera cam;
    cam.spec = &c;
    const fs::path p = resolve_path(dir, c.frames->path);
    cam.frames_dir = c.frames->kind == core::FramesKind::kImages ? p : p.parent_path();
    cam.timestamps_file = resolve_path(dir, default_timestamps_path(*c.frames));
    auto m = make_dirs(cam.frames_dir);
    if (!m) return m.error();
    w->impl_->cameras.emplace(c.id, std::move(cam));
  }
  return w;
}

core::Result<fs::path> SequenceWriter::frame_path(const std::string& camera_id,
                                                  std::int64_t frame_index) const {
  auto it = impl_->cameras.find(camera_id);
  if (it == impl_->cameras.end()) return core::Error{"unknown camera '" + camera_id + "'"};
  const core::FramesSpec& f = *it->second.spec->frames;
  if (f.kind != core::FramesKind::kImages) {
    return core::Error{"camera '" + camera_id + "': frames are a video, not image files"};
  }
  auto name = frame_file_name(f.pattern, frame_index);
  if (!name)
    return core::Error{"camera '" + camera_id + "': bad frame index " +
                       std::to_string(frame_index)};
  return it->second.frames_dir / *name;
}

core::Status SequenceWriter::add_frame(const std::string& camera_id, std::int64_t frame_index,
                                       core::UtcNs utc_ns, const std::string& file) {
  auto it = impl_->cameras.find(camera_id);
  if (it == impl_->cameras.end())
    return impl_->note(core::Error{"unknown camera '" + camera_id + "'"});
  Impl::Camera& cam = it->second;
  if (frame_index <= cam.last_index) {
    return impl_->note(core::Error{"camera '" + camera_id + "': frame index " +
                                   std::to_string(frame_index) + " not after " +
                                   std::to_string(cam.last_index)});
  }
  if (cam.last_t && utc_ns <= *cam.last_t) {
    return impl_->note(core::Error{"camera '" + camera_id + "': frame time " +
                                   std::to_string(utc_ns) + " not after " +
                                   std::to_string(*cam.last_t)});
  }
  if (!file.empty() && !columns_.timestamps_file) {
    return impl_->note(core::Error{"camera '" + camera_id +
                                   "': a frame file name needs WriterColumns::timestamps_file"});
  }
  const bool with_file = columns_.timestamps_file;
  auto w = lazy(cam.timestamps, cam.timestamps_file,
                [&](core::CsvWriter& cw) { write_timestamps_header(cw, with_file); });
  if (!w) return impl_->note(w.error());
  write_timestamps_row(**w, core::FrameTimestamp{frame_index, utc_ns, file, 0}, with_file);
  cam.last_index = frame_index;
  cam.last_t = utc_ns;
  return core::ok_status();
}

core::Status SequenceWriter::write_frame(const std::string& camera_id, std::int64_t frame_index,
                                         core::UtcNs utc_ns, const cv::Mat& image) {
  auto path = frame_path(camera_id, frame_index);
  if (!path) return impl_->note(path.error());
  auto it = impl_->cameras.find(camera_id);
  if (frame_index <= it->second.last_index || (it->second.last_t && utc_ns <= *it->second.last_t)) {
    return add_frame(camera_id, frame_index, utc_ns);  // reports the ordering error
  }
  auto s = write_frame_image(*path, image);
  if (!s) return impl_->note(s);
  return add_frame(camera_id, frame_index, utc_ns);
}

core::Status SequenceWriter::write_nav(const core::NavSample& s) {
  const NavSourceSpec spec = desc_.nav.value_or(NavSourceSpec{});
  const bool vel = columns_.nav_velocity, fix = columns_.nav_fix;
  auto w = lazy(impl_->nav, resolve_path(dir_, spec.file),
                [&](core::CsvWriter& cw) { write_nav_header(cw, vel, fix); });
  if (!w) return impl_->note(w.error());
  write_nav_row(**w, s, vel, fix);
  return core::ok_status();
}

core::Status SequenceWriter::write_attitude(const core::AttitudeSample& s) {
  const AttitudeSourceSpec spec = desc_.attitude.value_or(AttitudeSourceSpec{});
  const bool rates = columns_.attitude_rates;
  auto w = lazy(impl_->att, resolve_path(dir_, spec.file),
                [&](core::CsvWriter& cw) { write_attitude_header(cw, rates); });
  if (!w) return impl_->note(w.error());
  write_attitude_row(**w, s, rates);
  return core::ok_status();
}

namespace {
fs::path truth_file(const fs::path& dir, const fs::path& configured, const fs::path& standard) {
  return resolve_path(dir, configured.empty() ? standard : configured);
}
}  // namespace

core::Status SequenceWriter::write_ownship_truth(const OwnshipTruthRow& r) {
  const bool vel = columns_.ownship_velocity;
  auto w =
      lazy(impl_->ownship, truth_file(dir_, desc_.truth.ownship, standard_truth_paths().ownship),
           [&](core::CsvWriter& cw) { write_ownship_header(cw, vel); });
  if (!w) return impl_->note(w.error());
  write_ownship_row(**w, r, vel);
  return core::ok_status();
}

core::Status SequenceWriter::write_intruder_truth(const IntruderTruthRow& r) {
  const bool vel = columns_.intruder_velocity;
  auto w = lazy(impl_->intruders,
                truth_file(dir_, desc_.truth.intruders, standard_truth_paths().intruders),
                [&](core::CsvWriter& cw) { write_intruders_header(cw, vel); });
  if (!w) return impl_->note(w.error());
  write_intruders_row(**w, r, vel);
  return core::ok_status();
}

core::Status SequenceWriter::write_flare_truth(const FlareTruthRow& r) {
  auto w = lazy(impl_->flare, truth_file(dir_, desc_.truth.flare, standard_truth_paths().flare),
                [&](core::CsvWriter& cw) { write_flare_header(cw); });
  if (!w) return impl_->note(w.error());
  write_flare_row(**w, r);
  return core::ok_status();
}

core::Status SequenceWriter::write_flare_ghost_truth(const FlareGhostTruthRow& r) {
  const bool mag = columns_.ghost_magnification, inten = columns_.ghost_intensity;
  auto w = lazy(impl_->ghosts,
                truth_file(dir_, desc_.truth.flare_ghosts, standard_truth_paths().flare_ghosts),
                [&](core::CsvWriter& cw) { write_ghosts_header(cw, mag, inten); });
  if (!w) return impl_->note(w.error());
  write_ghosts_row(**w, r, mag, inten);
  return core::ok_status();
}

core::Status SequenceWriter::write_visibility_truth(const VisibilityTruthRow& r) {
  const bool occ = columns_.visibility_occluded, span = columns_.visibility_wingspan;
  auto w = lazy(impl_->visibility,
                truth_file(dir_, desc_.truth.visibility, standard_truth_paths().visibility),
                [&](core::CsvWriter& cw) { write_visibility_header(cw, occ, span); });
  if (!w) return impl_->note(w.error());
  write_visibility_row(**w, r, occ, span);
  return core::ok_status();
}

core::Status SequenceWriter::write_sky_mask(const std::string& camera_id, std::int64_t frame_index,
                                            const cv::Mat& mask) {
  if (!core::valid_camera_id(camera_id) || !impl_->cameras.count(camera_id)) {
    return impl_->note(core::Error{"unknown camera '" + camera_id + "'"});
  }
  if (mask.type() != CV_8UC1) return impl_->note(core::Error{"sky mask must be CV_8UC1"});
  auto name = frame_file_name("{index:06}.png", frame_index);
  if (!name) return impl_->note(core::Error{"bad frame index " + std::to_string(frame_index)});
  const fs::path folder =
      truth_file(dir_, desc_.truth.sky_mask, standard_truth_paths().sky_mask) / camera_id;
  if (!impl_->sky_mask_dirs_made.count(camera_id)) {
    auto d = make_dirs(folder);
    if (!d) return impl_->note(d);
    impl_->sky_mask_dirs_made.insert(camera_id);
  }
  auto s = write_frame_image(folder / *name, mask);
  if (!s) return impl_->note(s);
  impl_->sky_mask_written = true;
  return core::ok_status();
}

SequenceDescription SequenceWriter::written_description() const {
  SequenceDescription d = desc_;
  const TruthSpec std_paths = standard_truth_paths();
  auto pick = [](const fs::path& configured, const fs::path& standard, bool written) {
    if (!written) return fs::path{};
    return configured.empty() ? standard : configured;
  };
  d.truth.ownship = pick(desc_.truth.ownship, std_paths.ownship, impl_->ownship.has_value());
  d.truth.intruders =
      pick(desc_.truth.intruders, std_paths.intruders, impl_->intruders.has_value());
  d.truth.flare = pick(desc_.truth.flare, std_paths.flare, impl_->flare.has_value());
  d.truth.flare_ghosts =
      pick(desc_.truth.flare_ghosts, std_paths.flare_ghosts, impl_->ghosts.has_value());
  d.truth.visibility =
      pick(desc_.truth.visibility, std_paths.visibility, impl_->visibility.has_value());
  d.truth.sky_mask = pick(desc_.truth.sky_mask, std_paths.sky_mask, impl_->sky_mask_written);
  if (impl_->nav && !d.nav) d.nav = NavSourceSpec{};
  if (impl_->att && !d.attitude) d.attitude = AttitudeSourceSpec{};
  return d;
}

core::Status SequenceWriter::close() {
  auto close_one = [this](std::optional<core::CsvWriter>& w) {
    if (w) impl_->note(w->close());
  };
  for (auto& [id, cam] : impl_->cameras) close_one(cam.timestamps);
  close_one(impl_->nav);
  close_one(impl_->att);
  close_one(impl_->ownship);
  close_one(impl_->intruders);
  close_one(impl_->flare);
  close_one(impl_->ghosts);
  close_one(impl_->visibility);
  if (impl_->first_error) return *impl_->first_error;
  return core::ok_status();
}

}  // namespace aotrack::sequence
