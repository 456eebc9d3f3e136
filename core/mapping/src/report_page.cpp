#include "armap/mapping/report_page.hpp"

#include <cstdio>
#include <map>

namespace armap::mapping {
namespace {

std::string str(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void section(std::string& h, const std::string& title) { h += "<h2>" + html_escape(title) + "</h2>\n"; }

void image(std::string& h, const std::string& src, const std::string& alt, const char* cls = "") {
  h += "<img src=\"" + html_escape(src) + "\" alt=\"" + html_escape(alt) + "\" class=\"" + cls + "\" loading=\"eager\">";
}

void run_section(std::string& h, const nlohmann::json& s) {
  if (!s.is_object()) return;
  section(h, "The run");
  h += "<table>\n";
  const auto row = [&](const std::string& k, const std::string& v) {
    h += "<tr><th>" + html_escape(k) + "</th><td>" + html_escape(v) + "</td></tr>\n";
  };
  row("complete", s.value("complete", false) ? "yes" : "no");
  if (s.contains("error") && s["error"].is_string()) row("error", s["error"].get<std::string>());
  if (s.contains("flags") && s["flags"].is_array()) {
    std::string flags;
    for (const auto& f : s["flags"]) flags += (flags.empty() ? "" : ", ") + f.get<std::string>();
    row("flags", flags.empty() ? "none" : flags);
  }
  if (s.contains("wall_s") && s["wall_s"].is_number()) row("wall time", fixed(s["wall_s"].get<double>(), 1) + " s");
  // Why the page shows no lens images, where it shows none.
  if (s.contains("images") && s["images"].is_object() && s["images"].contains("why_none")) {
    row("lens images", str(s["images"], "why_none"));
  }
  h += "</table>\n";
  if (s.contains("stages") && s["stages"].is_array()) {
    h += "<table><tr><th>stage</th><th>wall s</th><th>cpu s</th><th>peak MB</th></tr>\n";
    for (const auto& st : s["stages"]) {
      h += "<tr><td>" + html_escape(str(st, "name")) + "</td><td>" + fixed(st.value("wall_s", 0.0), 2) + "</td><td>" +
           fixed(st.value("cpu_s", 0.0), 2) + "</td><td>" + fixed(st.value("peak_rss_mb", 0.0), 0) + "</td></tr>\n";
    }
    h += "</table>\n";
  }
}

void captures_section(std::string& h, const nlohmann::json& ar, const std::string& previews) {
  if (!ar.is_object() || !ar.contains("images") || !ar["images"].is_array() || ar["images"].empty()) return;
  section(h, "Captures: lens images and their depth maps");
  h += "<p>Depth: ray range from each lens, dark near, yellow at 10 m and beyond, black where the mesh has no surface.</p>\n";
  std::map<std::int64_t, std::vector<const nlohmann::json*>> by_capture;
  for (const auto& i : ar["images"]) by_capture[i.value("capture_id", std::int64_t{-1})].push_back(&i);
  for (const auto& [id, lenses] : by_capture) {
    h += "<h3>capture " + std::to_string(id) + "</h3>\n<div class=\"capture\">\n";
    for (const nlohmann::json* l : lenses) {
      const std::string lens = str(*l, "lens_id");
      h += "<figure>";
      const std::string img = str(*l, "image"), depth = str(*l, "depth");
      if (!img.empty()) {
        h += "<a href=\"" + html_escape(img) + "\">";
        image(h, img, "capture " + std::to_string(id) + " " + lens, "lens");
        h += "</a>";
      } else {
        h += "<div class=\"none\">no image</div>";
      }
      if (!depth.empty()) {
        const std::string preview = previews + depth.substr(depth.find('/') + 1);
        h += "<a href=\"" + html_escape(depth) + "\">";
        image(h, preview, "depth of capture " + std::to_string(id) + " " + lens, "lens");
        h += "</a>";
      } else {
        h += "<div class=\"none\">no depth map</div>";
      }
      h += "<figcaption>" + html_escape(lens) + "</figcaption></figure>\n";
    }
    h += "</div>\n";
  }
}

void files_section(std::string& h, const nlohmann::json& ar) {
  if (!ar.is_object() || !ar.contains("files") || !ar["files"].is_array()) return;
  section(h, "Files");
  h += "<table>\n";
  for (const auto& f : ar["files"]) {
    const std::string path = str(f, "path");
    h += "<tr><td><a href=\"" + html_escape(path) + "\">" + html_escape(path) + "</a></td><td>" + html_escape(str(f, "what")) +
         "</td></tr>\n";
  }
  h += "</table>\n";
}

constexpr const char* kStyle = R"(<style>
body { font-family: sans-serif; margin: 1.5em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; }
img.wide { max-width: 100%; border: 1px solid #ccc; }
img.lens { width: 100%; display: block; margin-bottom: 0.3em; }
div.capture { display: grid; grid-template-columns: repeat(4, 1fr); gap: 0.8em; }
figure { margin: 0; }
div.none { padding: 2em 0; text-align: center; background: #eee; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; }
</style>
)";

// Counts the images that loaded once the page has: what a headless browser reads back.
constexpr const char* kImageCheck = R"(<script>
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0, failed = [];
  for (var i = 0; i < imgs.length; ++i) {
    if (imgs[i].complete && imgs[i].naturalWidth > 0) ++ok; else failed.push(imgs[i].getAttribute('src'));
  }
  document.body.setAttribute('data-images-loaded', ok + ' of ' + imgs.length);
  document.body.setAttribute('data-images-failed', failed.join(' '));
});
</script>
)";

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string report_html(const ReportPage& page) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + html_escape(page.title) +
                  "</title>\n" + kStyle + "</head>\n<body>\n<h1>" + html_escape(page.title) + "</h1>\n";
  const std::string version = str(page.ar_map, "written_by");
  if (!version.empty()) h += "<p>" + html_escape(version) + ", from " + html_escape(str(page.ar_map, "bundle")) + "</p>\n";
  section(h, "The map from above");
  h += "<p>Coloured by height; the walk in black, accepted loop closures in red.</p>\n";
  image(h, "topview.png", "the map from above", "wide");
  h += "\n";
  run_section(h, page.summary);
  if (!page.evaluation.empty()) {
    section(h, "Evaluation against the ground truth");
    h += "<pre>" + html_escape(page.evaluation) + "</pre>\n";
    for (const std::string& p : page.evaluation_pictures) {
      image(h, p, p, "wide");
      h += "\n";
    }
  }
  captures_section(h, page.ar_map, page.depth_previews);
  files_section(h, page.ar_map);
  h += kImageCheck;
  h += "</body>\n</html>\n";
  return h;
}

}  // namespace armap::mapping
