#include "app/flare_json.h"

#include <map>
#include <string>

#include "core/angles.h"

namespace aotrack::app {

nlohmann::json flare_result_json(const flare::FlareResult& r, double time_ms) {
  nlohmann::json j;
  j["alpha_deg"] = core::rad2deg(r.alpha_rad);
  j["alpha_initial_deg"] = core::rad2deg(r.alpha_initial_rad);
  j["method"] = std::string(flare::method_name(r.method));
  j["converged"] = r.converged;
  j["iterations"] = r.iterations;
  j["widened_search"] = r.widened;
  j["sun_observed"] = r.sun_observed;
  j["searched"] = r.searched;
  j["no_light_source"] = r.no_light_source;
  j["sun_outside_fov_deg"] =
      r.sun_outside_fov_deg ? nlohmann::json(*r.sun_outside_fov_deg) : nlohmann::json();
  j["window_width_px"] = r.window_width_px;
  j["principal_point"] = {r.principal_point_px.x(), r.principal_point_px.y()};
  j["sun_px"] = r.sun_px ? nlohmann::json{r.sun_px->x(), r.sun_px->y()} : nlohmann::json();
  nlohmann::json flares = nlohmann::json::array();
  for (const auto& f : r.flares) {
    flares.push_back({{"x", f.centre_px.x()},
                      {"y", f.centre_px.y()},
                      {"radius", f.radius_px},
                      {"mask_radius", f.mask_radius_px},
                      {"m", f.m},
                      {"confidence", f.confidence},
                      {"track_id", f.track_id},
                      {"frames_seen", f.frames_seen},
                      {"missed_frames", f.missed_frames}});
  }
  j["flares"] = flares;
  int accepted = 0;
  int rim_fitted = 0;
  std::map<std::string, int> rejected;
  for (const auto& c : r.candidates) {
    if (c.reject == flare::RejectReason::kNone) {
      ++accepted;
      rim_fitted += c.rim_fitted ? 1 : 0;
    } else {
      ++rejected[std::string(flare::reject_name(c.reject))];
    }
  }
  j["candidates"] = {{"accepted", accepted}, {"rim_fitted", rim_fitted}, {"rejected", rejected}};
  j["time_ms"] = time_ms;
  return j;
}

}  // namespace aotrack::app
