#pragma once
// GDAL plumbing shared by the terrain sources: driver registration and capture of GDAL's error
// messages for the duration of a call, so that they become part of a core::Error instead of
// being printed to stderr. Internal to terrain/.

#include <string>

namespace aotrack::terrain::detail {

// Registers GDAL's drivers. GDALAllRegister() is idempotent and guarded inside GDAL, so this may
// be called before every open from any thread.
void ensure_gdal_registered();

// While alive, GDAL errors raised on this thread are collected here instead of printed.
// CPLPushErrorHandlerEx is per thread, so concurrent captures on other threads do not interfere.
class GdalErrorCapture {
 public:
  GdalErrorCapture();
  ~GdalErrorCapture();
  GdalErrorCapture(const GdalErrorCapture&) = delete;
  GdalErrorCapture& operator=(const GdalErrorCapture&) = delete;

  // The collected failure messages ("; " separated), empty if none.
  const std::string& messages() const { return messages_; }
  // " (GDAL: ...)" or "" - for appending to an error message.
  std::string suffix() const;

  void add(const std::string& m);

 private:
  std::string messages_;
};

}  // namespace aotrack::terrain::detail
