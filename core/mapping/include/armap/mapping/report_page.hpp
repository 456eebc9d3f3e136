// report.html: the page a person opens first in an AR Map folder. One self-contained file (inline
// style, no script or font from the network: the backpack's laptop is often offline): the top
// view with the walk and the loops, the run's flags and stages, the evaluation's table and
// pictures when there was one, every capture's lens images beside their depth maps, and a link to
// every file armap.json lists. Every path in it is relative to the folder.
//
// A few lines of script at the end count the images that loaded and write the count into
// <body data-images-loaded="N of M" data-images-failed="...">, so a headless browser can say
// whether the page rendered whole (tests/tools/armap-map/report_browser_test.py).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace armap::mapping {

struct ReportPage {
  std::string title;            // "AR Map of <bundle>"
  nlohmann::json summary;       // summary.json (null: none)
  nlohmann::json ar_map;        // armap.json (null: none)
  std::string evaluation;       // armap-eval's table (empty: not evaluated)
  std::vector<std::string> evaluation_pictures;  // relative paths of its PNGs
  std::string depth_previews = "depth_preview/";  // where each depth map's picture is, same relative names
};

std::string report_html(const ReportPage& page);

// &, <, >, " and ' as entities: every text and attribute value the page holds goes through it.
std::string html_escape(const std::string& text);

}  // namespace armap::mapping
