#include "mathchan/plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <span>
#include <sstream>

#include <fmt/format.h>
#include <plplot.h>
#include <unistd.h>

#include "mathchan/atomic_file.hpp"
#include "mathchan/error.hpp"

namespace mathchan {

namespace {

// PLplot keeps its streams in global state: one plot at a time.
std::mutex& plplot_mutex() {
  static std::mutex mutex;
  return mutex;
}

constexpr std::array<std::array<int, 3>, 12> kPalette{{
    {255, 255, 255},  // background
    {40, 40, 40},     // axes and text
    {31, 119, 180},
    {214, 39, 40},
    {44, 160, 44},
    {255, 127, 14},
    {148, 103, 189},
    {140, 86, 75},
    {23, 190, 207},
    {227, 119, 194},
    {127, 127, 127},
    {188, 189, 34},
}};
constexpr int kFirstSeriesColour = 2;
constexpr int kGridColour = 1;

int series_colour(std::size_t index) {
  const auto count = kPalette.size() - static_cast<std::size_t>(kFirstSeriesColour);
  return kFirstSeriesColour + static_cast<int>(index % count);
}

struct Range {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    min = std::min(min, v);
    max = std::max(max, v);
  }
  [[nodiscard]] bool valid() const { return min <= max; }
  // A range PLplot can draw: never empty, with a little room around the data.
  [[nodiscard]] Range padded(double fraction) const {
    Range r = *this;
    double span = r.max - r.min;
    if (span <= 0.0) span = std::max(std::abs(r.min), 1.0) * 0.1;
    r.min -= span * fraction;
    r.max += span * fraction;
    return r;
  }
};

// The indices of the samples inside the options' time window.
struct Window {
  std::size_t begin = 0;
  std::size_t end = 0;
};

Window window_of(const TimeBase& time, const PlotOptions& options) {
  Window w{0, time.size()};
  if (options.from) w.begin = time.lower_index(*options.from);
  if (options.to) {
    w.end = time.lower_index(*options.to);
    while (w.end < time.size() && time[w.end] <= *options.to) ++w.end;
  }
  if (w.end < w.begin) w.end = w.begin;
  return w;
}

struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::size_t colour = 0;  ///< index into the series colours
  std::string channel;     ///< the plotted channel's name ("" for a track)
};

struct Panel {
  std::string unit;
  std::vector<Series> series;
};

enum class Style { kLines, kPoints };

std::string unit_label(const std::string& unit) { return unit.empty() ? "value" : unit; }

// The y axis names the unit, or "channel [unit]" when every curve of the panel is the same
// channel (e.g. one channel of several logs).
std::string axis_label(const Panel& panel) {
  const std::string& channel = panel.series.front().channel;
  const bool one_channel =
      !channel.empty() && std::all_of(panel.series.begin(), panel.series.end(),
                                      [&](const Series& s) { return s.channel == channel; });
  if (!one_channel) return unit_label(panel.unit);
  return panel.unit.empty() ? channel : fmt::format("{} [{}]", channel, panel.unit);
}

std::vector<Panel> panels_by_unit(const std::vector<Series>& series,
                                  const std::vector<std::string>& units) {
  std::vector<Panel> panels;
  for (std::size_t i = 0; i < series.size(); ++i) {
    auto it = std::find_if(panels.begin(), panels.end(),
                           [&](const Panel& p) { return p.unit == units[i]; });
    if (it == panels.end()) {
      panels.push_back(Panel{units[i], {}});
      it = std::prev(panels.end());
    }
    it->series.push_back(series[i]);
  }
  return panels;
}

// Draws each run of finite points as its own line, so a gap is never bridged.
void draw_lines(const Series& s) {
  std::size_t i = 0;
  const std::size_t n = s.x.size();
  while (i < n) {
    while (i < n && !(std::isfinite(s.x[i]) && std::isfinite(s.y[i]))) ++i;
    std::size_t j = i;
    while (j < n && std::isfinite(s.x[j]) && std::isfinite(s.y[j])) ++j;
    if (j - i == 1) {
      plpoin(1, &s.x[i], &s.y[i], 1);
    } else if (j > i) {
      plline(static_cast<PLINT>(j - i), &s.x[i], &s.y[i]);
    }
    i = j;
  }
}

void draw_points(const Series& s) {
  std::vector<double> x;
  std::vector<double> y;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
      x.push_back(s.x[i]);
      y.push_back(s.y[i]);
    }
  }
  if (!x.empty()) plpoin(static_cast<PLINT>(x.size()), x.data(), y.data(), 1);
}

void draw_legend(const std::vector<Series>& series, Style style) {
  const auto n = series.size();
  std::vector<PLINT> opts(n, style == Style::kLines ? PL_LEGEND_LINE : PL_LEGEND_SYMBOL);
  std::vector<PLINT> colours(n);
  for (std::size_t i = 0; i < n; ++i) colours[i] = series_colour(series[i].colour);
  std::vector<const char*> texts(n);
  for (std::size_t i = 0; i < n; ++i) texts[i] = series[i].label.c_str();
  std::vector<PLINT> zeros(n, 0);
  std::vector<PLINT> ones(n, 1);
  std::vector<PLFLT> widths(n, 2.0);
  std::vector<PLFLT> scales(n, 1.0);
  std::vector<PLINT> symbol_numbers(n, 3);
  std::vector<const char*> symbols(n, "#(728)");
  PLFLT legend_width = 0.0;
  PLFLT legend_height = 0.0;
  pllegend(&legend_width, &legend_height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE, 0.01, 0.02, 0.06, 0,
           kGridColour, 1, 0, 0, static_cast<PLINT>(n), opts.data(), 1.0, 0.8, 1.8, 0.0,
           colours.data(), texts.data(), colours.data(), zeros.data(), scales.data(), widths.data(),
           colours.data(), ones.data(), widths.data(), colours.data(), scales.data(),
           symbol_numbers.data(), symbols.data());
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// A private temporary file PLplot can write to; removed when it goes out of scope.
class TempFile {
 public:
  explicit TempFile(const std::string& suffix) {
    std::string pattern =
        (std::filesystem::temp_directory_path() / ("mathchan-plot-XXXXXX" + suffix)).string();
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    const int fd = mkstemps(name.data(), static_cast<int>(suffix.size()));
    if (fd < 0) throw OutputError::CannotWrite(pattern, "cannot create a temporary file");
    close(fd);
    path_ = name.data();
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

struct Figure {
  std::vector<Panel> panels;
  std::string x_label;
  Style style = Style::kLines;
  bool equal_scales = false;
};

void check_size(const PlotOptions& options) {
  if (options.width < 100 || options.height < 100 || options.width > 20000 ||
      options.height > 20000) {
    throw UsageError(
        fmt::format("plot size {}x{} is out of range; use a width and height between 100 and 20000",
                    options.width, options.height));
  }
}

void render(const Figure& figure, const std::string& path, const PlotOptions& options) {
  const PlotFormat format = plot_format_for(path);
  check_size(options);
  Range x_range;
  for (const auto& panel : figure.panels)
    for (const auto& s : panel.series)
      for (double v : s.x) x_range.add(v);
  bool any_y = false;
  for (const auto& panel : figure.panels)
    for (const auto& s : panel.series)
      for (std::size_t i = 0; i < s.y.size(); ++i)
        any_y = any_y || (std::isfinite(s.y[i]) && std::isfinite(s.x[i]));
  if (!x_range.valid() || !any_y) {
    throw UsageError(fmt::format(
        "nothing to plot in '{}': the chosen channels have no finite sample in the window; "
        "widen --from/--to or pick other channels",
        path));
  }

  const std::string suffix = format == PlotFormat::kPng ? ".png" : ".svg";
  TempFile temp(suffix);
  {
    std::lock_guard lock(plplot_mutex());
    PLINT stream = 0;
    plmkstrm(&stream);
    // PLplot's own SVG device keeps text as <text> (searchable, selectable); cairo draws glyphs.
    plsdev(format == PlotFormat::kPng ? "pngcairo" : "svg");
    plsfnam(temp.path().c_str());
    plspage(0.0, 0.0, options.width, options.height, 0, 0);
    for (std::size_t i = 0; i < kPalette.size(); ++i) {
      plscol0(static_cast<PLINT>(i), kPalette[i][0], kPalette[i][1], kPalette[i][2]);
    }
    plinit();
    pladv(0);
    plschr(0.0, 0.75);

    const double left = 0.09;
    const double right = 0.97;
    const double bottom = 0.09;
    const double top = options.title.empty() ? 0.97 : 0.92;
    const double gap = 0.03;
    const auto n = static_cast<double>(figure.panels.size());
    const double height = (top - bottom - gap * (n - 1.0)) / n;
    for (std::size_t p = 0; p < figure.panels.size(); ++p) {
      const Panel& panel = figure.panels[p];
      Range y_range;
      for (const auto& s : panel.series)
        for (std::size_t i = 0; i < s.y.size(); ++i)
          if (std::isfinite(s.x[i])) y_range.add(s.y[i]);
      if (!y_range.valid()) y_range = Range{0.0, 1.0};
      const double panel_top = top - static_cast<double>(p) * (height + gap);
      Range xr =
          figure.style == Style::kLines && !figure.equal_scales ? x_range : x_range.padded(0.03);
      if (xr.max <= xr.min) xr = xr.padded(0.05);
      const Range yr = y_range.padded(0.05);
      plcol0(kGridColour);
      if (figure.equal_scales) {
        plvpas(left, right, panel_top - height, panel_top, 1.0);
      } else {
        plvpor(left, right, panel_top - height, panel_top);
      }
      plwind(xr.min, xr.max, yr.min, yr.max);
      plwidth(0.5);
      const bool last = p + 1 == figure.panels.size();
      plbox(last ? "bcgnst" : "bcgst", 0.0, 0, "bcgnstv", 0.0, 0);
      plwidth(1.0);
      plmtex("l", 5.0, 0.5, 0.5, axis_label(panel).c_str());
      if (last) plmtex("b", 3.0, 0.5, 0.5, figure.x_label.c_str());
      if (p == 0 && !options.title.empty()) plmtex("t", 1.5, 0.5, 0.5, options.title.c_str());
      plwidth(1.5);
      for (std::size_t s = 0; s < panel.series.size(); ++s) {
        plcol0(series_colour(panel.series[s].colour));
        if (figure.style == Style::kLines) {
          draw_lines(panel.series[s]);
        } else {
          draw_points(panel.series[s]);
        }
      }
      plwidth(1.0);
      plcol0(kGridColour);
      draw_legend(panel.series, figure.style);
    }
    plend1();
  }
  const std::string bytes = read_whole_file(temp.path());
  if (bytes.empty()) throw OutputError::CannotWrite(path, "the plotting library wrote nothing");
  write_file_atomically(
      path, [&](std::ostream& out) { out.write(bytes.data(), static_cast<long>(bytes.size())); },
      options.inputs);
}

Series series_against(const std::vector<double>& x, const Channel& channel, Window w) {
  Series s;
  s.label = channel.unit().empty() ? channel.name()
                                   : fmt::format("{} [{}]", channel.name(), channel.unit());
  s.channel = channel.name();
  s.x.assign(x.begin() + static_cast<long>(w.begin), x.begin() + static_cast<long>(w.end));
  const auto values = channel.values();
  s.y.assign(values.begin() + static_cast<long>(w.begin),
             values.begin() + static_cast<long>(w.end));
  return s;
}

void require_channels(const std::vector<ChannelPtr>& channels) {
  if (channels.empty()) throw UsageError("no channel to plot; name at least one channel");
  for (const auto& c : channels) {
    if (!c) throw UsageError("no channel to plot; name at least one channel");
  }
}

void require_aligned(const Channel& reference, const Channel& channel) {
  if (!channel.aligned_with(reference)) {
    throw GraphError(
        fmt::format("channel '{}' is not on the time base of '{}'; resample it onto '{}' first",
                    channel.name(), reference.name(), reference.name()));
  }
}

}  // namespace

PlotFormat plot_format_for(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return PlotFormat::kPng;
  if (ext == ".svg") return PlotFormat::kSvg;
  throw UsageError(
      fmt::format("cannot tell the image format of '{}'; name the output *.png or *.svg", path));
}

void plot_series(const std::vector<PlotSeries>& curves, const std::string& path,
                 const PlotOptions& options) {
  if (curves.empty()) throw UsageError("no channel to plot; name at least one channel");
  const bool against_x = curves.front().x != nullptr;
  bool monotonic = true;
  std::vector<Series> series;
  std::vector<std::string> units;
  for (const auto& curve : curves) {
    if (!curve.y) throw UsageError("no channel to plot; name at least one channel");
    if ((curve.x != nullptr) != against_x) {
      throw UsageError(fmt::format(
          "channel '{}' is plotted against {} while the first curve is against {}; plot every "
          "curve against the same axis",
          curve.y->name(), curve.x ? "a channel" : "time", against_x ? "a channel" : "time"));
    }
    std::vector<double> xs;
    Window w;
    if (against_x) {
      require_aligned(*curve.x, *curve.y);
      w = window_of(*curve.x->time_base(), options);
      const auto xv = curve.x->values();
      xs.assign(xv.begin(), xv.end());
      double previous = -std::numeric_limits<double>::infinity();
      for (std::size_t i = w.begin; i < w.end; ++i) {
        if (!std::isfinite(xs[i])) continue;
        if (xs[i] < previous) monotonic = false;
        previous = xs[i];
      }
    } else {
      const auto seconds = curve.y->time_base()->seconds();
      xs.assign(seconds.begin(), seconds.end());
      w = window_of(*curve.y->time_base(), options);
    }
    Series s = series_against(xs, *curve.y, w);
    if (!curve.label.empty()) s.label = curve.label;
    s.colour = curve.colour.value_or(series.size());
    series.push_back(std::move(s));
    units.push_back(curve.y->unit());
  }
  std::string x_label = "time [s]";
  if (against_x) {
    const Channel& x = *curves.front().x;
    x_label = x.unit().empty() ? x.name() : fmt::format("{} [{}]", x.name(), x.unit());
  }
  Figure figure{panels_by_unit(series, units), x_label, monotonic ? Style::kLines : Style::kPoints,
                false};
  render(figure, path, options);
}

void plot_time_series(const std::vector<ChannelPtr>& channels, const std::string& path,
                      const PlotOptions& options) {
  require_channels(channels);
  std::vector<PlotSeries> curves;
  for (const auto& c : channels) curves.push_back({c, nullptr, "", std::nullopt});
  plot_series(curves, path, options);
}

void plot_xy(const ChannelPtr& x, const std::vector<ChannelPtr>& channels, const std::string& path,
             const PlotOptions& options) {
  require_channels(channels);
  if (!x) throw UsageError("no channel for the x axis; name one with --x");
  std::vector<PlotSeries> curves;
  for (const auto& c : channels) curves.push_back({c, x, "", std::nullopt});
  plot_series(curves, path, options);
}

void plot_tracks(const std::vector<PlotTrack>& tracks, const std::string& path,
                 const PlotOptions& options) {
  if (tracks.empty()) throw UsageError("a track map needs a latitude and a longitude channel");
  constexpr double kEarthRadius = 6371008.8;
  constexpr double kRad = std::numbers::pi / 180.0;
  const auto valid_at = [](std::span<const double> lat, std::span<const double> lon,
                           std::size_t i) {
    return std::isfinite(lat[i]) && std::isfinite(lon[i]) && (lat[i] != 0.0 || lon[i] != 0.0);
  };
  std::optional<std::pair<double, double>> origin;
  std::vector<Series> series;
  for (const auto& track : tracks) {
    if (!track.latitude_deg || !track.longitude_deg) {
      throw UsageError("a track map needs a latitude and a longitude channel");
    }
    require_aligned(*track.latitude_deg, *track.longitude_deg);
    const Window w = window_of(*track.latitude_deg->time_base(), options);
    const auto lat = track.latitude_deg->values();
    const auto lon = track.longitude_deg->values();
    if (!origin) {
      for (std::size_t i = w.begin; i < w.end && !origin; ++i) {
        if (valid_at(lat, lon, i)) origin = std::make_pair(lat[i], lon[i]);
      }
      if (!origin) {
        throw UsageError(fmt::format(
            "nothing to plot in '{}': '{}' and '{}' have no valid position in the window", path,
            track.latitude_deg->name(), track.longitude_deg->name()));
      }
    }
    // Local tangent plane, equirectangular: exact enough over a test track.
    const double cos_lat0 = std::cos(origin->first * kRad);
    Series s;
    s.label = track.label.empty() ? "track" : track.label;
    s.colour = series.size();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = w.begin; i < w.end; ++i) {
      const bool valid = valid_at(lat, lon, i);
      s.x.push_back(valid ? (lon[i] - origin->second) * kRad * cos_lat0 * kEarthRadius : nan);
      s.y.push_back(valid ? (lat[i] - origin->first) * kRad * kEarthRadius : nan);
    }
    series.push_back(std::move(s));
  }
  Figure figure{{Panel{"north [m]", std::move(series)}}, "east [m]", Style::kLines, true};
  render(figure, path, options);
}

void plot_track(const ChannelPtr& latitude_deg, const ChannelPtr& longitude_deg,
                const std::string& path, const PlotOptions& options) {
  if (!latitude_deg || !longitude_deg) {
    throw UsageError("a track map needs a latitude and a longitude channel");
  }
  plot_tracks({PlotTrack{latitude_deg, longitude_deg, "track"}}, path, options);
}

}  // namespace mathchan
