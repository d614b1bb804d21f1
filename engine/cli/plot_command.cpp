#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "batch.hpp"
#include "command.hpp"
#include "commands.hpp"
#include "diagnostics.hpp"
#include "input_files.hpp"
#include "log_session.hpp"
#include "mathchan/error.hpp"
#include "mathchan/plot.hpp"
#include "mathchan/units.hpp"

namespace mathchan::cli {

namespace {

struct PlotCommandOptions {
  std::vector<std::string> positional;
  std::vector<std::string> channel_files;
  std::string x = "time";
  bool track = false;
  std::optional<double> from;
  std::optional<double> to;
  std::string title;
  int width = 1280;
  int height = 800;
  std::string output;
};

// `channel` in the unit `unit`, or unchanged when it already is.
ChannelPtr in_unit(const ChannelPtr& channel, const std::string& unit) {
  const auto conversion = unit_conversion(channel->unit(), unit);
  if (conversion.is_identity() && channel->unit() == unit) return channel;
  std::vector<double> values;
  for (double v : channel->values()) values.push_back(conversion.apply(v));
  ChannelInfo info = channel->info();
  info.unit = unit;
  return Channel::create(std::move(info), channel->time_base(), std::move(values));
}

// Distance travelled, integrated from the speed over ground by the registry's integral.
ChannelPtr distance_channel(const Registry& registry, LogSession& session) {
  ChannelPtr speed;
  try {
    speed = session.channel("speed_mps");
  } catch (const GraphError&) {
    speed = in_unit(session.channel("velocity"), "m/s");
  }
  auto result = registry.call("integral", {in_unit(speed, "m/s")});
  ChannelInfo info = result.channels.front()->info();
  info.name = "distance";
  info.unit = "m";
  return result.channels.front()->with_info(std::move(info));
}

// Latitude and longitude in degrees, East positive: the reader's derived channels, or the VBOX
// columns (minutes of arc, West positive).
std::pair<ChannelPtr, ChannelPtr> track_channels(LogSession& session) {
  try {
    return {session.channel("latitude_deg"), session.channel("longitude_deg")};
  } catch (const GraphError&) {
  }
  auto convert = [](const ChannelPtr& c, double scale) {
    std::vector<double> values;
    for (double v : c->values()) values.push_back(v * scale);
    ChannelInfo info = c->info();
    info.unit = "deg";
    return Channel::create(std::move(info), c->time_base(), std::move(values));
  };
  const ChannelPtr lat = session.channel("lat");
  const ChannelPtr lon = session.channel("long");
  return {convert(lat, 1.0 / 60.0), convert(lon, -1.0 / 60.0)};
}

}  // namespace

Command plot_command() {
  return {
      "plot", "Plot channels over time, distance or another channel, or the track map, to PNG/SVG",
      [](CLI::App& app, Context& context) -> Action {
        auto o = std::make_shared<PlotCommandOptions>();
        app.add_option("LOG CHANNEL", o->positional,
                       "The logs (files, folders or patterns), then the channels to plot (one "
                       "panel per unit; with several logs each channel of every log)")
            ->required();
        add_channel_file_option(app, o->channel_files,
                                "Channel file whose definitions can be plotted (repeatable)");
        app.add_option("--x", o->x, "Horizontal axis: time, distance or a channel")
            ->capture_default_str()
            ->type_name("time|distance|CHANNEL");
        app.add_flag("--track", o->track, "Draw the track map from latitude and longitude");
        app.add_option("--from", o->from, "First time shown, seconds")->type_name("T");
        app.add_option("--to", o->to, "Last time shown, seconds")->type_name("T");
        app.add_option("--title", o->title, "Title above the plot");
        app.add_option("--width", o->width, "Width in pixels")->capture_default_str();
        app.add_option("--height", o->height, "Height in pixels")->capture_default_str();
        app.add_option("-o,--output", o->output, "Image to write (*.png or *.svg)")
            ->required()
            ->type_name("OUT.png|OUT.svg");
        return [o, &context]() {
          (void)plot_format_for(o->output);
          // The leading arguments that name files, folders or patterns are the logs; the
          // channels follow.
          std::size_t first_channel = 0;
          while (first_channel < o->positional.size() &&
                 (std::filesystem::exists(o->positional[first_channel]) ||
                  names_several(o->positional[first_channel]))) {
            ++first_channel;
          }
          if (first_channel == 0) {
            throw UsageError(
                fmt::format("log '{}' does not exist; name the logs first, then the channels",
                            o->positional.front()));
          }
          const auto logs = expand_inputs(std::vector<std::string>(
              o->positional.begin(), o->positional.begin() + static_cast<long>(first_channel)));
          const std::vector<std::string> names(
              o->positional.begin() + static_cast<long>(first_channel), o->positional.end());
          for (const auto& name : names) {
            if (is_log_file_name(name)) {
              throw UsageError(fmt::format(
                  "log '{}' does not exist; name existing logs first, then the channels", name));
            }
          }
          if (names.empty() && !o->track) {
            throw UsageError("name the channels to plot after the logs, or use --track");
          }
          const ChannelSet channel_set = load_channel_set(context, o->channel_files);
          std::vector<std::unique_ptr<LogSession>> sessions;
          for (const auto& log : logs) {
            sessions.push_back(std::make_unique<LogSession>(context, log, channel_set));
          }
          const bool several = logs.size() > 1;
          PlotOptions options;
          options.title = !o->title.empty() ? o->title
                          : several         ? fmt::format("{} logs", logs.size())
                                            : logs.front();
          options.width = o->width;
          options.height = o->height;
          options.from = o->from;
          options.to = o->to;
          options.inputs = logs;
          for (const auto& f : o->channel_files) options.inputs.push_back(f);
          // With several logs the legend names the log's file: alone when the channel has its
          // panel to itself (the axis then names the channel), else before the channel.
          std::map<std::string, std::set<std::string>> names_of_unit;
          for (const auto& name : names) {
            names_of_unit[sessions.front()->channel(name)->unit()].insert(name);
          }
          const auto label = [&](const LogSession& session, const Channel& channel) {
            if (!several) return std::string();
            const std::string file = std::filesystem::path(session.path()).filename().string();
            if (names_of_unit[channel.unit()].size() == 1) return file;
            return channel.unit().empty()
                       ? fmt::format("{}: {}", file, channel.name())
                       : fmt::format("{}: {} [{}]", file, channel.name(), channel.unit());
          };
          if (o->track) {
            std::vector<PlotTrack> tracks;
            for (auto& session : sessions) {
              const auto [lat, lon] = track_channels(*session);
              tracks.push_back(
                  {lat, lon,
                   several ? std::filesystem::path(session->path()).filename().string() : "track"});
            }
            for (const auto& session : sessions) session->note_evaluation();
            write_output(context, o->output, "track map of " + count_text(tracks.size(), "log"),
                         [&] { plot_tracks(tracks, o->output, options); });
          } else {
            std::vector<PlotSeries> curves;
            for (const auto& name : names) {
              for (std::size_t l = 0; l < sessions.size(); ++l) {
                auto& session = sessions[l];
                const ChannelPtr y = session->channel(name);
                ChannelPtr x;
                if (o->x == "distance") {
                  x = distance_channel(context.registry, *session);
                } else if (o->x != "time") {
                  x = session->channel(o->x);
                }
                // With several logs each log keeps its colour in every panel.
                curves.push_back({y, x, label(*session, *y),
                                  several ? std::optional<std::size_t>(l) : std::nullopt});
              }
            }
            for (const auto& session : sessions) session->note_evaluation();
            write_output(context, o->output,
                         fmt::format("plot of {} in {}", count_text(curves.size(), "curve"),
                                     count_text(names_of_unit.size(), "panel")),
                         [&] { plot_series(curves, o->output, options); });
          }
          for (const auto& session : sessions) {
            print_log_warnings(context, session->path(), session->warnings());
          }
          return 0;
        };
      }};
}

}  // namespace mathchan::cli
