// report.html and armap.json (report_page.hpp, ar_map_index.hpp): every text escaped, the lens
// images beside their depth pictures, a link to every file, the image check's script; the index's
// frames, units and images.
#include <string>

#include <gtest/gtest.h>

#include "armap/mapping/ar_map_index.hpp"
#include "armap/mapping/report_page.hpp"

namespace armap::mapping {
namespace {

TEST(ReportPage, EscapesTextAndLinksEveryFile) {
  EXPECT_EQ(html_escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  LensPose pose;
  pose.capture_id = 7;
  pose.lens = 2;
  pose.lens_id = "cam2";
  ArMapIndex index;
  index.version = "armap-map 0.1.0";
  index.bundle = "/data/<office>";
  index.rig = "rig.yaml";
  index.files = {{"map.ply", "the map"}, {"depth/", "depth maps"}};
  index.images = {{&pose, "images/7/lens2.jpg", "depth/7/lens2.png"}};
  const nlohmann::json doc = ar_map_document(index);
  EXPECT_EQ(doc["format"], "armap-ar-map");
  EXPECT_EQ(doc["format_version"], 1);
  EXPECT_EQ(doc["images"][0]["capture_id"], 7);
  EXPECT_EQ(doc["images"][0]["depth"], "depth/7/lens2.png");
  EXPECT_EQ(doc["images"][0]["T_map_cam"]["q_xyzw"][3], 1.0);
  EXPECT_TRUE(doc["units"].contains("depth"));

  ReportPage page;
  page.title = "AR Map of <office>";
  page.ar_map = doc;
  page.summary = {{"complete", true}, {"flags", {"no_loop"}}, {"stages", {{{"name", "map"}, {"wall_s", 1.5}}}}};
  page.evaluation = "ATE < 1 cm";
  page.evaluation_pictures = {"error_topview.png"};
  const std::string h = report_html(page);
  EXPECT_EQ(h.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(h.find("<title>AR Map of &lt;office&gt;</title>"), std::string::npos);
  EXPECT_EQ(h.find("<office>"), std::string::npos);  // nothing unescaped
  EXPECT_NE(h.find("src=\"images/7/lens2.jpg\""), std::string::npos);
  EXPECT_NE(h.find("src=\"depth_preview/7/lens2.png\""), std::string::npos);
  EXPECT_NE(h.find("href=\"depth/7/lens2.png\""), std::string::npos);
  EXPECT_NE(h.find("href=\"map.ply\""), std::string::npos);
  EXPECT_NE(h.find("src=\"topview.png\""), std::string::npos);
  EXPECT_NE(h.find("src=\"error_topview.png\""), std::string::npos);
  EXPECT_NE(h.find("ATE &lt; 1 cm"), std::string::npos);
  EXPECT_NE(h.find("no_loop"), std::string::npos);
  EXPECT_NE(h.find("data-images-loaded"), std::string::npos);
  EXPECT_EQ(h.find("http"), std::string::npos);  // nothing fetched from the network
  // A run without lens images says why, in the run's table.
  ReportPage none;
  none.summary = {{"complete", true}, {"images", {{"captures", 0}, {"why_none", "the bundle has no captures"}}}};
  const std::string empty = report_html(none);
  EXPECT_NE(empty.find("<th>lens images</th><td>the bundle has no captures</td>"), std::string::npos) << empty;
  EXPECT_EQ(empty.find("Captures: lens images"), std::string::npos);
  // No summary, no index: still a page, with the top view.
  const std::string bare = report_html(ReportPage{});
  EXPECT_NE(bare.find("topview.png"), std::string::npos);
}

}  // namespace
}  // namespace armap::mapping
