// `ulr export-web`: the lumigraph as a static folder any web server can host — the
// viewer (index.html, JavaScript modules, WebGL2), the proxy as glTF binary, the views
// as JPEG with PNG masks, cameras as JSON — sized to a download and GPU-memory budget by
// measuring held-out PSNR of what the browser will show.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/web/web_budget.h"

namespace ulr {

struct WebExportOptions {
  std::filesystem::path bundle;   // bundle directory
  std::filesystem::path output;   // the folder to create
  bool force = false;             // replace an earlier export
  double budget_mb = 25.0;        // download, megabytes (10^6 bytes): a phone on a mobile network
  double gpu_memory_mb = 256.0;   // GPU memory the page may take, MiB: a phone's share
  int max_texture_size = 1024;    // longest side of a view; phones sample larger layers slowly
  int texture_size = 0;           // > 0: this size only (else the budget picks)
  int view_stride = 0;            // > 0: this stride only
  int jpeg_quality = 0;           // > 0: this quality only
  bool serve = false;             // then preview the folder on 127.0.0.1 (ServeFolder), until Ctrl-C
  int port = 8000;                // the port to serve it on
  void Check() const;
};

struct WebExportReport {
  std::filesystem::path output;
  WebSetting chosen;                     // download_bytes: the folder as written
  std::vector<WebSetting> measured;      // every setting rendered to choose
  size_t bundle_views = 0;
  double full_psnr_db = 0.0;             // the full bundle (every view, as `ulr render` loads it), same references
  double chosen_vs_full_psnr_db = 0.0;   // the chosen setting's renders against the full bundle's
  std::string scored_against;            // "held-out photos" or "the full bundle's renders"
  int layer_width = 0;
  int layer_height = 0;
  size_t mesh_faces = 0;         // the proxy shipped
  size_t bundle_mesh_faces = 0;  // the bundle's (more where it had to be simplified to fit)
};

WebExportReport RunWebExport(const WebExportOptions& options);
std::string FormatWebExportReport(const WebExportReport& report);

// Serves `folder` over HTTP on 127.0.0.1:`port` only (1..65535, as WebExportOptions::Check
// allows) with Python's http.server, which Debian ships, until interrupted; prints the
// address. Throws ulr::Error if it cannot start.
void ServeFolder(const std::filesystem::path& folder, int port);

}  // namespace ulr
