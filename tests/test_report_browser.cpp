// The replay's index.html in a real browser (issue 19 item 4): headless Chromium renders it
// at 600 px wide; the page must not overflow horizontally (tables scroll inside their own
// box, pictures shrink), every picture must load, and the screenshot must show content
// (text and the dark bird's-eye views), not a blank page.  SKIPs when no chromium is
// installed (Debian: apt-get install chromium).

#include <catch2/catch.hpp>

#include <cstdlib>
#include <map>
#include <string>

#include <stb_image.h>  // the implementation is in test_report_exports.cpp

#include "test_replay_support.hpp"

namespace {

using namespace otl::test::replay;

/// The first of the usual names of a Chromium binary on PATH, "" when none.
std::string find_chromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome", "google-chrome-stable"}) {
    const std::string probe = std::string("command -v ") + name + " >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return name;
  }
  return "";
}

/// Runs chromium headless on url at width x height with the extra flags; its output goes to log.
int chromium(const std::string& binary, const TempDir& dir, const std::string& flags, const std::string& url,
             int width, int height) {
  const std::string command = "timeout 120 " + binary +
                              " --headless --no-sandbox --disable-gpu --hide-scrollbars --allow-file-access-from-files"
                              " --user-data-dir=" + (dir / "profile") + " --window-size=" + std::to_string(width) +
                              "," + std::to_string(height) + " " + flags + " 'file://" + url + "' >" +
                              (dir / "chromium.log") + " 2>&1";
  return std::system(command.c_str());
}

/// What the probe script wrote into the page ("key=value" pairs), from the dumped DOM.
std::map<std::string, long> probe_values(const std::string& dom) {
  std::map<std::string, long> values;
  const std::size_t at = dom.find("<p id=\"otl-probe\">");
  if (at == std::string::npos) return values;
  const std::string text = dom.substr(at, dom.find("</p>", at) - at);
  // Each "key=value": key the run of [a-z_] before an '=', value the -?[0-9]+ after it.
  // (Scanned by hand: <regex> trips GCC's -Wmaybe-uninitialized under the asan preset.)
  const auto is_key = [](char c) { return (c >= 'a' && c <= 'z') || c == '_'; };
  const auto is_digit = [](char c) { return c >= '0' && c <= '9'; };
  for (std::size_t eq = text.find('='); eq != std::string::npos; eq = text.find('=', eq + 1)) {
    std::size_t key = eq;
    while (key > 0 && is_key(text[key - 1])) --key;
    std::size_t end = eq + 1;
    if (end < text.size() && text[end] == '-') ++end;
    const std::size_t digits = end;
    while (end < text.size() && is_digit(text[end])) ++end;
    if (key == eq || end == digits) continue;
    values[text.substr(key, eq - key)] = std::stol(text.substr(eq + 1, end - eq - 1));
  }
  return values;
}

// Measures the page once everything has loaded, then writes the numbers into the page.
const char* const kProbe = R"(<script>
window.addEventListener('load', function () {
  var images = document.images, loaded = 0;
  for (var i = 0; i < images.length; ++i) if (images[i].complete && images[i].naturalWidth > 0) ++loaded;
  var root = document.documentElement, wide = 0;
  var all = document.body.getElementsByTagName('*');
  for (var k = 0; k < all.length; ++k) if (all[k].getBoundingClientRect().right > root.clientWidth + 1 &&
      !all[k].closest('.scroll')) ++wide;
  var p = document.createElement('p');
  p.id = 'otl-probe';
  p.textContent = 'scroll_width=' + root.scrollWidth + ' client_width=' + root.clientWidth + ' images=' +
      images.length + ' loaded=' + loaded + ' wide=' + wide + ' height=' + root.scrollHeight;
  document.body.appendChild(p);
});
</script>
)";

}  // namespace

TEST_CASE("replay report in headless Chromium at 600 px: renders, pictures load, no horizontal overflow",
          "[report][browser]") {
  const std::string binary = find_chromium();
  if (binary.empty()) {
    WARN("SKIPPED: no chromium on PATH (apt-get install chromium): the browser check of index.html did not run");
    return;
  }
  TempDir dir("browser");
  const std::string out = dir / "out";
  REQUIRE(replay({drive_dir(), "--out", out, "--no-comparators", "--pictures", "2"}) == 0);
  // The page with the probe, beside index.html so every relative picture path still works.
  std::string html = read_text(out + "/index.html");
  const std::size_t body_end = html.rfind("</body>");
  REQUIRE(body_end != std::string::npos);
  html.insert(body_end, kProbe);
  const std::string probe_page = out + "/probe.html";
  write_text(probe_page, html);

  REQUIRE(chromium(binary, dir, "--virtual-time-budget=10000 --dump-dom", probe_page, 600, 800) == 0);
  // --dump-dom writes the DOM on stdout, which went to the log with chromium's own noise.
  const std::map<std::string, long> v = probe_values(read_text(dir / "chromium.log"));
  INFO(read_text(dir / "chromium.log").substr(0, 2000));
  REQUIRE(v.count("scroll_width") == 1);
  CHECK(v.at("client_width") <= 600);
  CHECK(v.at("scroll_width") <= v.at("client_width"));  // nothing sticks out to the right
  CHECK(v.at("wide") == 0);                              // ... outside a scroll box
  CHECK(v.at("images") >= 5);                            // 3 charts + 2 bird's-eye views
  CHECK(v.at("loaded") == v.at("images"));

  // A screenshot of the whole page at 600 px: content, and the dark bird's-eye views.
  const long height = std::min(16000L, std::max(800L, v.at("height")));
  const std::string shot = dir / "page.png";
  REQUIRE(chromium(binary, dir, "--virtual-time-budget=10000 --screenshot=" + shot, out + "/index.html", 600,
                   static_cast<int>(height)) == 0);
  int w = 0;
  int h = 0;
  int channels = 0;
  unsigned char* pixels = stbi_load(shot.c_str(), &w, &h, &channels, 3);
  REQUIRE(pixels != nullptr);
  CHECK(w == 600);
  CHECK(h == height);
  std::size_t ink = 0;        // not the white page
  std::size_t view_rows = 0;  // rows crossing a bird's-eye view: 150+ px of its background in a row
  for (int r = 0; r < h; ++r) {
    int run = 0;
    bool in_view = false;
    for (int c = 0; c < w; ++c) {
      const unsigned char* p = pixels + 3 * (static_cast<long>(r) * w + c);
      ink += p[0] < 200 || p[1] < 200 || p[2] < 200 ? 1U : 0U;
      const bool background = std::abs(p[0] - 12) <= 4 && std::abs(p[1] - 12) <= 4 && std::abs(p[2] - 16) <= 4;
      run = background ? run + 1 : 0;
      in_view = in_view || run >= 150;
    }
    view_rows += in_view ? 1U : 0U;
  }
  stbi_image_free(pixels);
  const double area = static_cast<double>(w) * static_cast<double>(h);
  CHECK(static_cast<double>(ink) / area > 0.02);
  CHECK(view_rows > 2U * 200U);  // two views, each more than 200 px high on the page
}
