#include "hgi/sim/textures.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "hgi/sim/texture_bank.h"

namespace hgi::sim {

namespace {

// Fixed art-direction constants of the generators. They shape how things look, not what the
// simulation means, so they live here rather than in the settings.
constexpr int kMinGray = 8;
constexpr int kMaxGray = 247;
constexpr double kCloudCell = 24.0;  // texels per cell of the low-frequency stain noise

int Gray(double v) { return std::clamp(static_cast<int>(std::lround(v)), kMinGray, kMaxGray); }
cv::Scalar G(double v) { return cv::Scalar(Gray(v)); }

/// Metres-to-texels mapping of one facade: x from the left edge, h above the facade's foot.
struct Canvas {
  cv::Mat img;
  double sx = 1, sy = 1, height_m = 1;

  int X(double x_m) const { return static_cast<int>(std::lround(x_m * sx)); }
  int Y(double h_m) const { return static_cast<int>(std::lround((height_m - h_m) * sy)); }
  /// Rectangle from (x0, h0) to (x1, h1) in metres, h upward.
  cv::Rect R(double x0, double h0, double x1, double h1) const {
    const int left = X(std::min(x0, x1)), right = X(std::max(x0, x1));
    const int top = Y(std::max(h0, h1)), bottom = Y(std::min(h0, h1));
    return cv::Rect(left, top, std::max(1, right - left), std::max(1, bottom - top)) &
           cv::Rect(0, 0, img.cols, img.rows);
  }
  void Fill(const cv::Rect& r, double gray) { cv::rectangle(img, r, G(gray), cv::FILLED); }
  void Outline(const cv::Rect& r, double gray, int thickness) {
    cv::rectangle(img, r, G(gray), thickness);
  }
};

/// Adds low-frequency stains and texel grain, both deterministic from the seed.
void AddNoise(cv::Mat* img, double stain_amplitude, double grain_amplitude, std::uint64_t seed) {
  Rng rng(seed);
  const int cw = std::max(2, static_cast<int>(img->cols / kCloudCell));
  const int ch = std::max(2, static_cast<int>(img->rows / kCloudCell));
  cv::Mat coarse(ch, cw, CV_32F);
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x) coarse.at<float>(y, x) = static_cast<float>(rng.uniform(-1, 1));
  cv::Mat stains;
  cv::resize(coarse, stains, img->size(), 0, 0, cv::INTER_CUBIC);
  const std::uint64_t grain_seed = rng.next64();
  for (int y = 0; y < img->rows; ++y) {
    auto* row = img->ptr<std::uint8_t>(y);
    const float* s = stains.ptr<float>(y);
    for (int x = 0; x < img->cols; ++x) {
      const float grain =
          HashUnit(grain_seed, static_cast<std::uint64_t>(y), static_cast<std::uint64_t>(x)) +
          HashUnit(grain_seed + 1, static_cast<std::uint64_t>(y), static_cast<std::uint64_t>(x)) -
          1.0f;
      const double v = row[x] + stain_amplitude * s[x] + grain_amplitude * grain;
      row[x] = static_cast<std::uint8_t>(std::clamp(static_cast<int>(v), 0, 255));
    }
  }
}

/// Text centred in a box, as large as fits.
void PutFittedText(cv::Mat* img, const std::string& text, const cv::Rect& box, double gray,
                   int font, int thickness) {
  if (box.width < 4 || box.height < 4 || text.empty()) return;
  int baseline = 0;
  const cv::Size unit = cv::getTextSize(text, font, 1.0, thickness, &baseline);
  const double scale = std::min(0.72 * box.height / std::max(1, unit.height),
                                0.9 * box.width / std::max(1, unit.width));
  if (scale <= 0.05) return;
  const cv::Size size = cv::getTextSize(text, font, scale, thickness, &baseline);
  const cv::Point origin(box.x + (box.width - size.width) / 2,
                         box.y + (box.height + size.height) / 2);
  cv::putText(*img, text, origin, font, scale, G(gray), thickness, cv::LINE_AA);
}

int RandomFont(Rng& rng) {
  static const int kFonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX,
                               cv::FONT_HERSHEY_COMPLEX, cv::FONT_HERSHEY_TRIPLEX,
                               cv::FONT_HERSHEY_PLAIN};
  return kFonts[rng.integer(0, 4)];
}

/// Opposite-enough gray for text or a frame on a background.
double Contrast(Rng& rng, double background) {
  return background > 128 ? rng.uniform(15, 70) : rng.uniform(175, 240);
}

enum class Material { kPlaster, kBrick, kPanels, kStone, kSiding };

void DrawMaterial(Canvas* c, Material m, double base, Rng& rng) {
  c->img.setTo(G(base));
  const double w_m = c->img.cols / c->sx;
  const double h_m = c->height_m;
  switch (m) {
    case Material::kPlaster:
      break;
    case Material::kBrick:
    case Material::kStone: {
      const double bw = m == Material::kBrick ? rng.uniform(0.35, 0.5) : rng.uniform(0.6, 1.0);
      const double bh = m == Material::kBrick ? rng.uniform(0.14, 0.2) : rng.uniform(0.3, 0.5);
      const double mortar = base + (rng.chance(0.5) ? 35 : -35);
      const double jitter = m == Material::kBrick ? 22 : 14;
      int row = 0;
      for (double h = 0; h < h_m; h += bh, ++row) {
        const double shift = (row % 2) * bw / 2;
        for (double x = -shift; x < w_m; x += bw) {
          const cv::Rect r = c->R(x, h, x + bw, h + bh);
          c->Fill(r, base + rng.uniform(-jitter, jitter));
          c->Outline(r, mortar, 1);
        }
      }
      break;
    }
    case Material::kPanels: {
      const double pw = rng.uniform(1.2, 3.0), ph = rng.uniform(1.0, 3.0);
      for (double h = 0; h < h_m; h += ph)
        for (double x = 0; x < w_m; x += pw) {
          const cv::Rect r = c->R(x, h, x + pw, h + ph);
          c->Fill(r, base + rng.uniform(-14, 14));
          c->Outline(r, base - 45, 2);
        }
      break;
    }
    case Material::kSiding: {
      const double step = rng.uniform(0.18, 0.3);
      for (double h = 0; h < h_m; h += step)
        cv::line(c->img, {0, c->Y(h)}, {c->img.cols - 1, c->Y(h)}, G(base - 40), 1);
      break;
    }
  }
}

/// One window of an upper floor: frame, glass with a reflection gradient, mullions, sill.
struct WindowStyle {
  double frame_m = 0.08;
  double frame_gray = 220;
  int mullions = 0;  // 0 none, 1 vertical, 2 cross
  bool shutters = false;
  double shutter_gray = 90;
};

void DrawWindow(Canvas* c, double x0, double h0, double w, double h, const WindowStyle& s,
                double wall, Rng& rng) {
  const cv::Rect outer = c->R(x0, h0, x0 + w, h0 + h);
  c->Fill(outer, s.frame_gray);
  const double f = s.frame_m;
  const cv::Rect glass = c->R(x0 + f, h0 + f, x0 + w - f, h0 + h - f);
  const bool lit = rng.chance(0.18);
  const double g0 = lit ? rng.uniform(140, 200) : rng.uniform(25, 80);
  const double g1 = g0 + rng.uniform(-25, 45);
  for (int y = glass.y; y < glass.y + glass.height; ++y) {
    const double t = glass.height > 1 ? double(y - glass.y) / (glass.height - 1) : 0;
    cv::line(c->img, {glass.x, y}, {glass.x + glass.width - 1, y}, G(g0 + (g1 - g0) * t), 1);
  }
  if (rng.chance(0.3)) {  // curtain or blind covering part of the glass
    const double cover = rng.uniform(0.2, 0.6);
    c->Fill(c->R(x0 + f, h0 + h - f - cover * (h - 2 * f), x0 + w - f, h0 + h - f),
            rng.uniform(120, 230));
  }
  const int t = std::max(1, c->X(f * 0.6));
  if (s.mullions >= 1) {
    const int xm = c->X(x0 + w / 2);
    cv::line(c->img, {xm, glass.y}, {xm, glass.y + glass.height}, G(s.frame_gray), t);
  }
  if (s.mullions >= 2) {
    const int ym = c->Y(h0 + h * 0.62);
    cv::line(c->img, {glass.x, ym}, {glass.x + glass.width, ym}, G(s.frame_gray), t);
  }
  if (s.shutters) {
    c->Fill(c->R(x0 - w * 0.35, h0, x0 - 0.03, h0 + h), s.shutter_gray);
    c->Fill(c->R(x0 + w + 0.03, h0, x0 + w * 1.35, h0 + h), s.shutter_gray);
  }
  c->Fill(c->R(x0 - 0.08, h0 - 0.12, x0 + w + 0.08, h0), wall > 128 ? wall - 55 : wall + 55);
}

/// A poster: a photo when one is given, else shapes and a headline.
void DrawPoster(Canvas* c, const cv::Rect& r, const TextureSettings& settings, Rng& rng) {
  if (r.width < 6 || r.height < 6) return;
  if (!settings.photos.empty() && rng.chance(0.5)) {
    const cv::Mat& photo = settings.photos[static_cast<std::size_t>(
        rng.integer(0, static_cast<int>(settings.photos.size()) - 1))];
    cv::Mat fitted;
    cv::resize(photo, fitted, r.size(), 0, 0, cv::INTER_AREA);
    fitted.copyTo(c->img(r));
  } else {
    const double bg = rng.uniform(30, 230);
    c->Fill(r, bg);
    const int shapes = rng.integer(2, 5);
    for (int i = 0; i < shapes; ++i) {
      const cv::Point p(r.x + rng.integer(0, r.width - 1), r.y + rng.integer(0, r.height - 1));
      const int rad = std::max(2, static_cast<int>(rng.uniform(0.1, 0.35) * r.width));
      if (rng.chance(0.5))
        cv::circle(c->img, p, rad, G(rng.uniform(0, 255)), cv::FILLED, cv::LINE_AA);
      else
        cv::rectangle(c->img, cv::Rect(p.x - rad, p.y - rad / 2, 2 * rad, rad) & r,
                      G(rng.uniform(0, 255)), cv::FILLED);
    }
    const cv::Rect headline(r.x, r.y + r.height * 3 / 4, r.width, r.height / 4);
    c->Fill(headline, bg > 128 ? 30 : 225);
    PutFittedText(&c->img, RandomWord(rng, rng.integer(3, 7)), headline, bg > 128 ? 225 : 30,
                  RandomFont(rng), 1);
  }
  c->Outline(r, 20, 1);
}

void DrawShopFloor(Canvas* c, double width_m, double floor_h, double plinth, double wall,
                   const TextureSettings& settings, Rng& rng) {
  double x = rng.uniform(0.2, 1.0);
  const double board_h = rng.uniform(0.45, 0.8);
  while (x < width_m - 2.5) {
    const double shop_w = std::min(width_m - x - 0.3, rng.uniform(3.5, 8.0));
    if (shop_w < 2.5) break;
    // Sign board with the shop's name.
    const double board_bg = rng.uniform(20, 235);
    const cv::Rect board = c->R(x, floor_h - board_h - 0.15, x + shop_w, floor_h - 0.15);
    c->Fill(board, board_bg);
    c->Outline(board, Contrast(rng, board_bg), 2);
    PutFittedText(&c->img, RandomWord(rng, rng.integer(3, 9)), board, Contrast(rng, board_bg),
                  RandomFont(rng), rng.integer(1, 2));
    // Door and display window with goods in it.
    const double door_w = rng.uniform(0.9, 1.4);
    const bool door_left = rng.chance(0.5);
    const double door_x = door_left ? x + 0.2 : x + shop_w - door_w - 0.2;
    const double top = floor_h - board_h - 0.35;
    c->Fill(c->R(door_x, plinth, door_x + door_w, top), rng.uniform(15, 60));
    c->Outline(c->R(door_x, plinth, door_x + door_w, top), rng.uniform(150, 230), 2);
    const double wx0 = door_left ? door_x + door_w + 0.2 : x + 0.2;
    const double wx1 = door_left ? x + shop_w - 0.2 : door_x - 0.2;
    if (wx1 - wx0 > 0.8) {
      const cv::Rect win = c->R(wx0, plinth + 0.4, wx1, top);
      c->Fill(win, rng.uniform(25, 70));
      const int goods = rng.integer(3, 9);
      for (int i = 0; i < goods; ++i) {
        const double gx = rng.uniform(wx0, wx1 - 0.3), gw = rng.uniform(0.15, 0.6);
        const double gh = rng.uniform(0.2, 1.0);
        c->Fill(c->R(gx, plinth + 0.45, std::min(wx1, gx + gw), plinth + 0.45 + gh),
                rng.uniform(60, 230));
      }
      c->Outline(win, rng.uniform(160, 240), 3);
    }
    if (rng.chance(settings.poster_probability) && x + shop_w + 1.6 < width_m) {
      DrawPoster(c, c->R(x + shop_w + 0.2, plinth + 0.6, x + shop_w + 1.3, plinth + 2.2), settings,
                 rng);
      x += 1.5;
    }
    x += shop_w + rng.uniform(0.2, 0.8);
  }
  (void)wall;
}

void DrawResidentialFloor(Canvas* c, double width_m, double floor_h, double plinth, double wall,
                          const TextureSettings& settings, Rng& rng) {
  const double door_w = rng.uniform(1.0, 1.8);
  const double door_x = rng.uniform(0.5, std::max(0.6, width_m - door_w - 0.5));
  const cv::Rect door = c->R(door_x, plinth, door_x + door_w, std::min(floor_h - 0.3, 2.6));
  c->Fill(door, rng.uniform(20, 110));
  c->Outline(door, Contrast(rng, wall), 3);
  // House number plate beside the door.
  const cv::Rect plate = c->R(door_x + door_w + 0.15, 1.8, door_x + door_w + 0.55, 2.1);
  c->Fill(plate, 220);
  PutFittedText(&c->img, std::to_string(rng.integer(1, 199)), plate, 25, cv::FONT_HERSHEY_SIMPLEX,
                1);
  for (double x = 0.6; x < width_m - 1.2; x += rng.uniform(2.2, 3.2)) {
    if (x + 1.2 > door_x - 0.2 && x < door_x + door_w + 0.7) continue;
    if (rng.chance(settings.poster_probability * 0.5))
      DrawPoster(c, c->R(x, plinth + 0.5, x + 0.9, plinth + 1.9), settings, rng);
    else
      DrawWindow(c, x, plinth + 0.9, 1.1, 1.4, WindowStyle{}, wall, rng);
  }
}

}  // namespace

std::string RandomWord(Rng& rng, int letters) {
  static const char kConsonants[] = "BCDFGHKLMNPRSTVZ";
  static const char kVowels[] = "AEIOU";
  std::string word;
  for (int i = 0; i < letters; ++i)
    word += (i % 2 == 0) ? kConsonants[rng.integer(0, 15)] : kVowels[rng.integer(0, 4)];
  return word;
}

cv::Mat MakeFacadeTexture(const FacadeSpec& spec, const TextureSettings& s, std::uint64_t seed) {
  Rng rng(seed);
  const int w = PowerOfTwoAtLeast(spec.width_m * s.facade_texels_per_metre, s.facade_min_size,
                                  s.facade_max_size);
  const int h = PowerOfTwoAtLeast(spec.height_m * s.facade_texels_per_metre, s.facade_min_size,
                                  s.facade_max_size);
  Canvas c{cv::Mat(h, w, CV_8UC1), w / spec.width_m, h / spec.height_m, spec.height_m};
  const auto material = static_cast<Material>(rng.integer(0, 4));
  const double wall = rng.uniform(70, 205);
  DrawMaterial(&c, material, wall, rng);

  const double plinth = s.plinth_height;
  const double ground = rng.uniform(s.ground_floor_min, s.ground_floor_max);
  const double floor_h = rng.uniform(s.floor_height_min, s.floor_height_max);
  const double cornice = rng.uniform(0.3, 0.7);
  const double bay = rng.uniform(2.0, 3.6);
  const double win_w = bay * rng.uniform(0.38, 0.66);
  const double win_h = floor_h * rng.uniform(0.42, 0.6);
  WindowStyle style;
  style.frame_m = rng.uniform(0.05, 0.12);
  style.frame_gray = rng.chance(0.5) ? rng.uniform(190, 240) : rng.uniform(20, 70);
  style.mullions = rng.integer(0, 2);
  style.shutters = rng.chance(0.2);
  style.shutter_gray = Contrast(rng, wall);
  const bool bands = rng.chance(0.5);
  const double band_gray = wall + (rng.chance(0.5) ? 40 : -40);

  const int columns = std::max(1, static_cast<int>((spec.width_m - 0.6) / bay));
  const double margin = (spec.width_m - columns * bay) / 2;
  const double top_of_floors = spec.height_m - cornice;
  for (double f0 = plinth + ground; f0 + floor_h <= top_of_floors + 0.3; f0 += floor_h) {
    if (bands) c.Fill(c.R(0, f0 - 0.12, spec.width_m, f0 + 0.12), band_gray);
    const bool balconies = rng.chance(0.25);
    for (int i = 0; i < columns; ++i) {
      if (rng.chance(0.04)) continue;  // a blind bay
      const double x0 = margin + i * bay + (bay - win_w) / 2;
      DrawWindow(&c, x0, f0 + 0.85, win_w, win_h, style, wall, rng);
      if (balconies && i % 2 == 0) {
        const cv::Rect rail = c.R(x0 - 0.3, f0 + 0.05, x0 + win_w + 0.3, f0 + 0.95);
        c.Outline(rail, Contrast(rng, wall), 2);
        for (int x = rail.x; x < rail.x + rail.width; x += 3)
          cv::line(c.img, {x, rail.y}, {x, rail.y + rail.height}, G(Contrast(rng, wall)), 1);
      }
    }
  }
  if (rng.chance(s.shop_probability))
    DrawShopFloor(&c, spec.width_m, plinth + ground, plinth, wall, s, rng);
  else
    DrawResidentialFloor(&c, spec.width_m, plinth + ground, plinth, wall, s, rng);

  // Cornice with dentils, plinth at the foot, and a drainpipe.
  const double cg = wall + (rng.chance(0.5) ? 45 : -45);
  c.Fill(c.R(0, spec.height_m - cornice, spec.width_m, spec.height_m), cg);
  for (double x = 0.1; x < spec.width_m; x += 0.5)
    c.Fill(c.R(x, spec.height_m - cornice - 0.15, x + 0.2, spec.height_m - cornice), cg - 30);
  c.Fill(c.R(0, 0, spec.width_m, plinth), wall * 0.45);
  const double pipe_x = rng.chance(0.5) ? 0.2 : spec.width_m - 0.35;
  c.Fill(c.R(pipe_x, plinth, pipe_x + 0.12, spec.height_m - cornice), rng.uniform(40, 120));

  AddNoise(&c.img, 10, s.grain_amplitude, rng.next64());
  return c.img;
}

cv::Mat MakeSideWallTexture(const TextureSettings& s, std::uint64_t seed) {
  Rng rng(seed);
  const int size = 256;
  const double metres = size / s.facade_texels_per_metre;
  Canvas c{cv::Mat(size, size, CV_8UC1), size / metres, size / metres, metres};
  const double wall = rng.uniform(70, 200);
  DrawMaterial(&c, rng.chance(0.5) ? Material::kBrick : Material::kPlaster, wall, rng);
  WindowStyle style;
  style.frame_gray = Contrast(rng, wall);
  // A grid of small windows, some bricked up, and a painted word: side walls fill much of the
  // view past a gap and must not be blank.
  const double row = metres / 3, column = metres / rng.integer(2, 4);
  for (double h = 1.0; h < metres - 1.5; h += row)
    for (double x = 0.4; x < metres - 1.2; x += column)
      if (rng.chance(0.8)) DrawWindow(&c, x + rng.uniform(0, 0.4), h, 0.9, 1.2, style, wall, rng);
  if (rng.chance(0.5)) {
    const cv::Rect box = c.R(0.5, 0.6, metres - 0.5, 1.0);
    PutFittedText(&c.img, RandomWord(rng, rng.integer(4, 8)), box, Contrast(rng, wall),
                  RandomFont(rng), 2);
  }
  AddNoise(&c.img, 12, s.grain_amplitude, rng.next64());
  return c.img;
}

cv::Mat MakeRoadTexture(const TextureSettings& s, double band_width_m, double period_m,
                        double parking_lane_m, std::uint64_t seed) {
  Rng rng(seed);
  Canvas c{cv::Mat(s.road_length_texels, s.road_width_texels, CV_8UC1),
           s.road_width_texels / band_width_m, s.road_length_texels / period_m, period_m};
  const double asphalt = rng.uniform(75, 105);
  c.img.setTo(G(asphalt));
  // Patches of newer or older asphalt and manhole covers.
  for (int i = 0; i < 24; ++i) {
    const double x = rng.uniform(0, band_width_m - 2), h = rng.uniform(0, period_m - 3);
    c.Fill(c.R(x, h, x + rng.uniform(0.8, 3.5), h + rng.uniform(1.0, 5.0)),
           asphalt + rng.uniform(-25, 20));
  }
  for (int i = 0; i < 6; ++i)
    cv::circle(c.img, {c.X(rng.uniform(2, band_width_m - 2)), c.Y(rng.uniform(1, period_m - 1))},
               std::max(2, c.X(0.35)), G(asphalt - 35), cv::FILLED, cv::LINE_AA);
  for (int i = 0; i < 30; ++i) {  // cracks
    cv::Point p(c.X(rng.uniform(0, band_width_m)), c.Y(rng.uniform(0, period_m)));
    for (int k = 0; k < 6; ++k) {
      const cv::Point q = p + cv::Point(rng.integer(-6, 6), rng.integer(-14, 14));
      cv::line(c.img, p, q, G(asphalt - 40), 1);
      p = q;
    }
  }
  const double line_w = 0.15;
  const double paint = 215;
  const double edge = 0.3;
  c.Fill(c.R(edge, 0, edge + line_w, period_m), paint);
  c.Fill(c.R(band_width_m - edge - line_w, 0, band_width_m - edge, period_m), paint);
  const double dash = 3.0, gap = 5.0;  // a period of 8 m divides the default texture period
  const double mid = band_width_m / 2;
  for (double h = 0; h < period_m; h += dash + gap) {
    c.Fill(c.R(mid - line_w / 2, h, mid + line_w / 2, h + dash), paint);
    for (double lane : {parking_lane_m, band_width_m - parking_lane_m})
      c.Fill(c.R(lane - line_w / 2, h, lane + line_w / 2, h + 1.0), paint - 30);
  }
  // A zebra crossing and a painted word once per period.
  const double zebra = rng.uniform(10, period_m - 20);
  for (double x = edge + 0.5; x < band_width_m - edge - 0.5; x += 1.0)
    c.Fill(c.R(x, zebra, x + 0.5, zebra + 3.0), paint);
  const double word_h = rng.uniform(zebra + 10, period_m - 4);
  const cv::Rect word_box =
      c.R(mid + 0.6, word_h, band_width_m - parking_lane_m - 0.4, word_h + 2.5);
  static const char* kWords[] = {"STOP", "BUS", "SLOW", "TAXI", "30"};
  cv::Mat word_img(word_box.width, word_box.height, CV_8UC1, cv::Scalar(0));
  PutFittedText(&word_img, kWords[rng.integer(0, 4)], cv::Rect(0, 0, word_img.cols, word_img.rows),
                255, cv::FONT_HERSHEY_SIMPLEX, 2);
  cv::Mat rotated;
  cv::rotate(word_img, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  if (rotated.size() == word_box.size()) c.img(word_box).setTo(G(paint), rotated > 128);
  AddNoise(&c.img, 8, 22, rng.next64());
  return c.img;
}

cv::Mat MakeSidewalkTexture(const TextureSettings& s, double width_m, double period_m,
                            std::uint64_t seed) {
  Rng rng(seed);
  const int n = s.sidewalk_texels;
  Canvas c{cv::Mat(n, n, CV_8UC1), n / width_m, n / period_m, period_m};
  const double base = rng.uniform(120, 165);
  c.img.setTo(G(base));
  const double slab = rng.uniform(0.6, 1.0);
  const double curb = 0.25;
  for (double h = 0; h < period_m; h += slab)
    for (double x = curb; x < width_m; x += slab) {
      const cv::Rect r = c.R(x, h, x + slab, h + slab);
      c.Fill(r, base + rng.uniform(-16, 16));
      c.Outline(r, base - 45, 1);
    }
  c.Fill(c.R(0, 0, curb, period_m), base + 50);
  cv::line(c.img, {c.X(curb), 0}, {c.X(curb), n - 1}, G(base - 70), 2);
  cv::line(c.img, {0, 0}, {0, n - 1}, G(45), 2);
  AddNoise(&c.img, 10, 18, rng.next64());
  return c.img;
}

cv::Mat MakeCarTexture(const TextureSettings& s, std::uint64_t seed) {
  // Atlas: the left half is the side view, cabin (windows) above v = 0.4 and body below;
  // the right half holds, top to bottom, windscreen, front, rear window and back.
  Rng rng(seed);
  const int n = s.car_texels;
  cv::Mat img(n, n, CV_8UC1);
  const double body = rng.chance(0.5) ? rng.uniform(25, 90) : rng.uniform(150, 235);
  img.setTo(G(body));
  const int half = n / 2;
  const int cabin_bottom = n * 2 / 5;
  const double glass = rng.uniform(25, 60);
  // Side: two windows with a pillar, door seams, handle, sill and wheels.
  cv::rectangle(img, cv::Rect(half / 12, n / 20, half * 5 / 6, cabin_bottom - n / 10), G(glass),
                cv::FILLED);
  cv::line(img, {half / 2, n / 20}, {half / 2, cabin_bottom}, G(body), std::max(2, n / 40));
  cv::line(img, {half / 2, cabin_bottom}, {half / 2, n * 4 / 5}, G(body - 50), 2);
  cv::line(img, {half / 5, cabin_bottom}, {half / 5, n * 4 / 5}, G(body - 50), 2);
  cv::rectangle(img, cv::Rect(half * 3 / 10, n / 2, half / 10, n / 30), G(body + 60), cv::FILLED);
  cv::rectangle(img, cv::Rect(0, n * 3 / 4, half, n / 24), G(body - 40), cv::FILLED);
  for (int cx : {half / 5, half * 4 / 5}) {
    cv::circle(img, {cx, n * 15 / 16}, n / 8, G(18), cv::FILLED, cv::LINE_AA);
    cv::circle(img, {cx, n * 15 / 16}, n / 18, G(170), cv::FILLED, cv::LINE_AA);
  }
  // Windscreen (top quarter) and rear window (third quarter).
  for (int y0 : {0, half}) {
    cv::rectangle(img, cv::Rect(half + half / 10, y0 + n / 40, half * 4 / 5, n / 4 - n / 20),
                  G(glass + rng.uniform(0, 30)), cv::FILLED);
  }
  // Front (second quarter) and back (last quarter): lights, grille or bumper, plate.
  for (int q = 0; q < 2; ++q) {
    const int y0 = n / 4 + q * half;
    for (int lx : {half + half / 12, half + half * 3 / 4})
      cv::rectangle(img, cv::Rect(lx, y0 + n / 24, half / 6, n / 16), G(q == 0 ? 235 : 60),
                    cv::FILLED);
    cv::rectangle(img, cv::Rect(half + half / 12, y0 + n * 3 / 16, half * 5 / 6, n / 32),
                  G(body - 45), cv::FILLED);
    const cv::Rect plate(half + half * 3 / 8, y0 + n / 10, half / 4, n / 16);
    cv::rectangle(img, plate, G(230), cv::FILLED);
    PutFittedText(&img, RandomWord(rng, 4), plate, 20, cv::FONT_HERSHEY_PLAIN, 1);
  }
  AddNoise(&img, 6, 8, rng.next64());
  return img;
}

cv::Mat MakeSignTexture(const TextureSettings& s, std::uint64_t seed) {
  Rng rng(seed);
  const int n = s.sign_texels;
  cv::Mat img(n, n, CV_8UC1);
  const double bg = rng.chance(0.5) ? rng.uniform(200, 240) : rng.uniform(20, 60);
  img.setTo(G(bg));
  const double fg = bg > 128 ? 25 : 230;
  cv::rectangle(img, cv::Rect(3, 3, n - 6, n - 6), G(fg), 4);
  if (rng.chance(0.4)) {
    cv::circle(img, {n / 2, n / 3}, n / 6, G(fg), 4, cv::LINE_AA);
    PutFittedText(&img, std::to_string(rng.integer(1, 9) * 10),
                  cv::Rect(n / 3, n / 5, n / 3, n / 4), fg, cv::FONT_HERSHEY_SIMPLEX, 2);
  } else {
    cv::arrowedLine(img, {n / 5, n / 3}, {n * 4 / 5, n / 3}, G(fg), 5, cv::LINE_AA, 0, 0.3);
  }
  PutFittedText(&img, RandomWord(rng, rng.integer(3, 6)), cv::Rect(8, n / 2, n - 16, n / 3), fg,
                RandomFont(rng), 2);
  AddNoise(&img, 4, 6, rng.next64());
  return img;
}

cv::Mat MakePoleTexture(std::uint64_t seed) {
  cv::Mat img(64, 16, CV_8UC1, cv::Scalar(95));
  for (int y = 0; y < img.rows; y += 16) cv::line(img, {0, y}, {15, y}, cv::Scalar(60), 1);
  AddNoise(&img, 6, 10, seed);
  return img;
}

}  // namespace hgi::sim
