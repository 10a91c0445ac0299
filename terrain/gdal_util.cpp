#include "terrain/gdal_util.h"

#include <cpl_error.h>
#include <gdal.h>

namespace aotrack::terrain::detail {

namespace {

void CPL_STDCALL collect_handler(CPLErr level, CPLErrorNum /*code*/, const char* message) {
  if (level < CE_Failure && level != CE_Warning) return;
  auto* capture = static_cast<GdalErrorCapture*>(CPLGetErrorHandlerUserData());
  if (capture != nullptr && message != nullptr && level >= CE_Failure) capture->add(message);
}

}  // namespace

void ensure_gdal_registered() {
  if (GDALGetDriverCount() == 0) GDALAllRegister();
}

GdalErrorCapture::GdalErrorCapture() { CPLPushErrorHandlerEx(collect_handler, this); }

GdalErrorCapture::~GdalErrorCapture() { CPLPopErrorHandler(); }

void GdalErrorCapture::add(const std::string& m) {
  if (messages_.size() > 2000) return;  // a corrupt file can raise thousands
  if (!messages_.empty()) messages_ += "; ";
  messages_ += m;
}

std::string GdalErrorCapture::suffix() const {
  return messages_.empty() ? std::string() : " (GDAL: " + messages_ + ")";
}

}  // namespace aotrack::terrain::detail
