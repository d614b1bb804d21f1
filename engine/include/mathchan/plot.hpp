#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mathchan/channel.hpp"
#include "mathchan/export.hpp"

namespace mathchan {

/// Image formats a plot can be written in.
enum class PlotFormat { kPng, kSvg };

/// The format named by the extension of `path` (".png" or ".svg", any case); throws UsageError
/// naming the path otherwise.
[[nodiscard]] MATHCHAN_API PlotFormat plot_format_for(const std::string& path);

/// How a plot looks and which part of the log it shows.
struct PlotOptions {
  std::string title;
  int width = 1280;  ///< pixels (PNG) or points (SVG)
  int height = 800;
  std::optional<double> from;       ///< first time shown, seconds of the log's time base
  std::optional<double> to;         ///< last time shown
  std::vector<std::string> inputs;  ///< files the plot was made from; never overwritten
};

/// Plots `channels` against time in stacked panels, one panel (and y axis) per distinct unit in
/// the order the units first appear, all sharing the time axis. NaN samples break a line, they
/// are never joined over. Writes the image atomically to `path` in the format of its extension.
/// Throws UsageError when `channels` is empty or the window holds no finite sample, OutputError
/// when the file cannot be written.
MATHCHAN_API void plot_time_series(const std::vector<ChannelPtr>& channels, const std::string& path,
                                   const PlotOptions& options = {});

/// Plots `channels` against the channel `x` (e.g. distance, or lateral acceleration for an ISO
/// 4138 sideslip plot), one panel per unit of the y channels. Lines when `x` never decreases in
/// the window, points otherwise. Every channel must share `x`'s time base (GraphError naming
/// the channel otherwise). Throws like plot_time_series.
MATHCHAN_API void plot_xy(const ChannelPtr& x, const std::vector<ChannelPtr>& channels,
                          const std::string& path, const PlotOptions& options = {});

/// Plots the track from latitude and longitude in decimal degrees (north and east positive) as
/// east/north metres from the first valid position, with equal scales on both axes. Both
/// channels must share a time base (GraphError otherwise).
MATHCHAN_API void plot_track(const ChannelPtr& latitude_deg, const ChannelPtr& longitude_deg,
                             const std::string& path, const PlotOptions& options = {});

/// One curve of an overlay: `y` against time (`x` null) or against `x` (same time base as `y`),
/// named `label` in the legend ("" = "name [unit]"). Curves with the same `colour` (an index
/// into the palette, e.g. the log's) share their colour; without one each curve gets the next.
struct PlotSeries {
  ChannelPtr y;
  ChannelPtr x;
  std::string label;
  std::optional<std::size_t> colour;
};

/// Plots curves from one or several logs (e.g. the same channel of every run), one panel per
/// unit of `y`, a legend entry per curve. Either every curve is against time or every curve is
/// against an `x` (UsageError otherwise); the x axis is labelled from the first `x`. Lines, or
/// points when an `x` is not monotonic in the window. Throws like plot_time_series.
MATHCHAN_API void plot_series(const std::vector<PlotSeries>& series, const std::string& path,
                              const PlotOptions& options = {});

/// One track of a track map, named `label` in the legend.
struct PlotTrack {
  ChannelPtr latitude_deg;
  ChannelPtr longitude_deg;
  std::string label;
};

/// Plots several tracks on one map, all as east/north metres from the first valid position of
/// the first track (so runs on the same ground overlay), with equal scales and a legend.
/// Throws like plot_track; UsageError when no track has a valid position.
MATHCHAN_API void plot_tracks(const std::vector<PlotTrack>& tracks, const std::string& path,
                              const PlotOptions& options = {});

}  // namespace mathchan
