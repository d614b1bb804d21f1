#include "io/log_builder.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "io/producer_profile.hpp"
#include "io/time_policy.hpp"
#include "mathchan/error.hpp"
#include "mathchan/units.hpp"

namespace mathchan {

std::string to_identifier(std::string_view name) {
  std::string out;
  bool pending = false;
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    const bool ok =
        (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) {
      pending = !out.empty();
      continue;
    }
    if (pending && out.back() != '_' && c != '_') out += '_';
    pending = false;
    out += ch;
  }
  if (out.empty()) return "channel";
  if (out.front() >= '0' && out.front() <= '9') out.insert(out.begin(), '_');
  return out;
}

}  // namespace mathchan

namespace mathchan::io {

namespace {

// The largest satellites field decoded (VBOX writes three digits: the count plus flag bits).
constexpr double kMaxSatsField = 65535.0;

void make_names_unique(std::vector<ColumnSpec>& specs, FileMetadata& meta) {
  std::set<std::string> taken;
  std::map<std::string, std::size_t> first_column;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    ChannelInfo& info = specs[i].info;
    const std::string base = to_identifier(info.name);
    std::string name = base;
    for (int k = 2; taken.contains(name); ++k) name = fmt::format("{}_{}", base, k);
    if (name != base) {
      meta.warnings.push_back(
          fmt::format("{}: column {} '{}' repeats the name of column {}; it is called '{}'",
                      meta.source_path, i + 1, info.original_name, first_column[base] + 1, name));
    } else {
      first_column[base] = i;
    }
    taken.insert(name);
    info.name = name;
  }
}

void apply_overrides(std::vector<ColumnSpec>& specs, const ReadOptions& options,
                     FileMetadata& meta) {
  std::set<std::string> used;
  for (auto& spec : specs) {
    for (const auto& key : {spec.info.name, spec.info.original_name}) {
      if (const auto it = options.conventions.find(key); it != options.conventions.end()) {
        spec.info.convention = it->second;
        spec.info.attributes["profile"] = "override";
        used.insert(key);
      }
      if (const auto it = options.units.find(key); it != options.units.end()) {
        spec.info.unit = it->second;
        used.insert(key);
      }
    }
  }
  std::vector<std::string> names;
  for (const auto& spec : specs) names.push_back(spec.info.name);
  auto check = [&](const std::string& key, const char* what) {
    if (used.contains(key)) return;
    meta.warnings.push_back(fmt::format("{}: the {} given for channel '{}' matches no column{}",
                                        meta.source_path, what, key,
                                        did_you_mean(nearest_names(key, names))));
  };
  for (const auto& [key, value] : options.conventions) check(key, "sign convention");
  for (const auto& [key, value] : options.units) check(key, "unit");
}

std::string unique_name(const Dataset& dataset, const std::string& wanted, FileMetadata& meta) {
  std::string name = wanted;
  for (int k = 2; dataset.contains(name); ++k) name = fmt::format("{}_{}", wanted, k);
  if (name != wanted) {
    meta.warnings.push_back(fmt::format(
        "the file already has a channel '{}'; the derived one is called '{}'", wanted, name));
  }
  return name;
}

ChannelPtr derived(const std::string& name, const std::string& unit, const std::string& what,
                   const ChannelPtr& input, std::vector<double> values) {
  ChannelInfo info;
  info.name = name;
  info.unit = unit;
  info.description = what;
  info.attributes["derived"] = "standard";
  info.attributes["inputs"] = input->name();
  return Channel::create(std::move(info), input->time_base(), std::move(values));
}

// latitude_deg, longitude_deg, speed_mps, sats_count, brake_trigger, dgps.
void add_standard_channels(Dataset& dataset,
                           const std::vector<std::pair<std::string, ChannelPtr>>& roles,
                           const std::string& producer) {
  FileMetadata& meta = dataset.metadata();
  std::vector<ChannelPtr> extra;
  auto add = [&](const std::string& name, const std::string& unit, const std::string& what,
                 const ChannelPtr& input, std::vector<double> values) {
    auto channel = derived(unique_name(dataset, name, meta), unit, what, input, std::move(values));
    dataset.add(channel);
  };
  for (const auto& [role, channel] : roles) {
    const auto v = channel->values();
    if (role == "lat" || role == "long") {
      double scale = 1.0;
      if (channel->unit() == "arcmin") {
        scale = 1.0 / 60.0;
      } else if (!channel->unit().empty() && units_compatible(channel->unit(), "deg")) {
        scale = unit_conversion(channel->unit(), "deg").scale;
      }
      // VBOX longitude in minutes is positive West.
      if (role == "long" && channel->unit() == "arcmin") scale = -scale;
      std::vector<double> out(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] * scale;
      if (role == "lat") {
        add("latitude_deg", "deg", "latitude in degrees, North positive", channel, std::move(out));
      } else {
        add("longitude_deg", "deg", "longitude in degrees, East positive", channel, std::move(out));
      }
    } else if (role == "speed") {
      const std::string unit = channel->unit().empty() ? "km/h" : channel->unit();
      if (!units_compatible(unit, "m/s")) continue;
      const UnitConversion c = unit_conversion(unit, "m/s");
      std::vector<double> out(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) out[i] = c.apply(v[i]);
      add("speed_mps", "m/s", "speed over ground in m/s", channel, std::move(out));
    } else if (role == "sats") {
      const bool flags = producer == "vbox";
      std::vector<double> count(v.size());
      std::vector<double> brake(v.size());
      std::vector<double> dgps(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) {
        // The field is a whole number of satellites (with VBOX's flag bits); anything else is
        // no count at all.
        if (!std::isfinite(v[i]) || v[i] < 0 || v[i] > kMaxSatsField || std::trunc(v[i]) != v[i]) {
          count[i] = brake[i] = dgps[i] = std::nan("");
          continue;
        }
        const auto bits = static_cast<unsigned>(v[i]);
        count[i] = flags ? static_cast<double>(bits & 0x1Fu) : static_cast<double>(bits);
        brake[i] = flags ? static_cast<double>((bits >> 6) & 1u) : 0.0;
        dgps[i] = flags ? static_cast<double>((bits >> 7) & 1u) : 0.0;
      }
      add("sats_count", "count", "satellites used in the fix", channel, std::move(count));
      if (flags) {
        add("brake_trigger", "", "1 while the brake trigger input is active (sats +64)", channel,
            std::move(brake));
        add("dgps", "", "1 while the fix is differential (sats +128)", channel, std::move(dgps));
      }
    }
  }
}

bool same_bits(double a, double b) noexcept {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void merge(TimeDefects& into, const TimeDefects& from) {
  into.duplicate_rows += from.duplicate_rows;
  into.repeated_times += from.repeated_times;
  into.backward_jumps += from.backward_jumps;
  into.gaps += from.gaps;
  into.dropped_rows += from.dropped_rows;
  into.gap_threshold_s = std::max(into.gap_threshold_s, from.gap_threshold_s);
  into.events.insert(into.events.end(), from.events.begin(), from.events.end());
}

}  // namespace

std::vector<Dataset> build_datasets(Table table, const ReadOptions& options) {
  FileMetadata& meta = table.metadata;
  meta.producer = options.producer.empty() ? detect_producer(meta, meta.format) : options.producer;
  if (std::find(known_producers().begin(), known_producers().end(), meta.producer) ==
      known_producers().end()) {
    std::string list;
    for (const auto& p : known_producers()) list += (list.empty() ? "" : ", ") + p;
    throw UsageError(fmt::format("unknown producer '{}'; use one of: {}", meta.producer, list));
  }
  make_names_unique(table.specs, meta);
  apply_profile(meta.producer, table.specs);
  apply_overrides(table.specs, options, meta);
  for (auto& spec : table.specs) {
    if (spec.shape.decimals > 0 || spec.shape.exponent) {
      spec.info.attributes["decimals"] = std::to_string(spec.shape.decimals);
    } else {
      spec.info.attributes["decimals"] = "0";
    }
    if (spec.shape.exponent) spec.info.attributes["exponent"] = "1";
  }
  if (table.groups.empty()) {
    ColumnGroup all;
    for (std::size_t i = 0; i < table.specs.size(); ++i) all.columns.push_back(i);
    table.groups.push_back(std::move(all));
  }
  const bool split = options.split_at_gaps || options.split_at_backward_jumps;
  if (split && table.groups.size() > 1) {
    meta.warnings.push_back(
        "the file has several time bases (one per source); it is not split into segments");
  }
  TimeDefects defects = meta.time_defects;  // midnight roll-overs found while reading
  ReadOptions group_options = options;
  if (table.groups.size() > 1) {
    group_options.split_at_gaps = false;
    group_options.split_at_backward_jumps = false;
  }
  // One selection per group; the first kept time of all groups is t = 0.
  std::vector<TimeSelection> selections;
  std::vector<std::vector<double>> group_seconds;
  double t0 = std::numeric_limits<double>::infinity();
  for (const auto& group : table.groups) {
    std::vector<double> seconds;
    if (group.rows.empty()) {
      seconds = table.seconds;
    } else {
      seconds.reserve(group.rows.size());
      for (const auto r : group.rows) seconds.push_back(table.seconds[r]);
    }
    auto file_row = [&group](std::size_t i) { return group.rows.empty() ? i : group.rows[i]; };
    auto same_row = [&](std::size_t a, std::size_t b) {
      for (const auto c : group.columns) {
        if (!same_bits(table.values[c][file_row(a)], table.values[c][file_row(b)])) return false;
      }
      return true;
    };
    auto line_of = [&](std::size_t i) { return table.line_of(file_row(i)); };
    TimeSelection selection = select_rows(seconds, same_row, line_of, table.file, group_options);
    for (auto& e : selection.defects.events) e.row = file_row(e.row);
    if (!selection.kept.empty()) t0 = std::min(t0, seconds[selection.kept.front()]);
    selections.push_back(std::move(selection));
    group_seconds.push_back(std::move(seconds));
  }
  if (!std::isfinite(t0)) t0 = 0.0;
  std::optional<double> utc;
  if (table.utc_of_seconds_zero) utc = std::fmod(*table.utc_of_seconds_zero + t0, 86400.0);
  for (auto& s : selections) {
    // the report's times are relative to the common t = 0
    const auto g = static_cast<std::size_t>(&s - selections.data());
    const double shift = group_seconds[g].empty() ? 0.0 : group_seconds[g].front() - t0;
    for (auto& e : s.defects.events) {
      e.from_s += shift;
      e.to_s += shift;
    }
    merge(defects, s.defects);
  }
  for (auto& e : defects.events) {
    if (e.kind == TimeDefectKind::kMidnightRollover) {
      e.from_s -= t0;
      e.to_s -= t0;
    }
  }
  std::stable_sort(defects.events.begin(), defects.events.end(),
                   [](const TimeDefect& a, const TimeDefect& b) { return a.row < b.row; });
  const std::size_t segments = selections.size() == 1 ? selections[0].segment_starts.size() : 1;
  defects.segments = segments;

  std::vector<Dataset> datasets(segments, Dataset(meta));
  for (auto& d : datasets) d.metadata().time_defects = defects;
  std::vector<std::vector<std::pair<std::string, ChannelPtr>>> roles(segments);
  for (std::size_t g = 0; g < table.groups.size(); ++g) {
    const ColumnGroup& group = table.groups[g];
    const TimeSelection& sel = selections[g];
    const std::vector<double>& seconds = group_seconds[g];
    auto file_row = [&group](std::size_t i) { return group.rows.empty() ? i : group.rows[i]; };
    // Usually every row is kept in place: then the columns move as they are.
    bool every_row = group.rows.empty();
    for (std::size_t k = 0; every_row && k < sel.kept.size(); ++k) every_row = sel.kept[k] == k;
    for (std::size_t s = 0; s < segments; ++s) {
      const std::size_t from = segments == 1 ? 0 : sel.segment_starts[s];
      const std::size_t to =
          segments == 1 || s + 1 == segments ? sel.kept.size() : sel.segment_starts[s + 1];
      std::vector<double> times(to - from);
      for (std::size_t k = from; k < to; ++k) times[k - from] = seconds[sel.kept[k]] - t0;
      const TimeBasePtr time = TimeBase::create(std::move(times), utc, table.file);
      for (const auto c : group.columns) {
        std::vector<double> values;
        if (segments == 1) {
          values = std::move(table.values[c]);
          if (!every_row) {
            for (std::size_t k = 0; k < sel.kept.size(); ++k) {
              values[k] = values[file_row(sel.kept[k])];
            }
          }
          values.resize(sel.kept.size());
        } else {
          values.resize(to - from);
          for (std::size_t k = from; k < to; ++k) {
            values[k - from] = table.values[c][file_row(sel.kept[k])];
          }
        }
        ChannelPtr channel = Channel::create(table.specs[c].info, time, std::move(values));
        datasets[s].add(channel);
        if (!table.specs[c].role.empty()) {
          bool seen = false;
          for (const auto& [role, _] : roles[s]) seen = seen || role == table.specs[c].role;
          if (!seen) roles[s].emplace_back(table.specs[c].role, channel);
        }
      }
    }
  }
  for (std::size_t s = 0; s < segments; ++s) {
    add_standard_channels(datasets[s], roles[s], meta.producer);
  }
  return datasets;
}

}  // namespace mathchan::io
