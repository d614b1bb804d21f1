#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "mathchan/channel.hpp"
#include "mathchan/error.hpp"
#include "mathchan/export.hpp"
#include "mathchan/expression.hpp"

namespace mathchan {

/// `const name[unit] = value`: a named number; `--const name=value` overrides it.
struct ConstantDef {
  std::string name;
  double value = 0.0;
  std::string unit;
  std::string description;
  SourceLocation where;
};

/// `alias CODE = channel`: lets expressions say CODE for a channel (VBOX letter codes).
struct AliasDef {
  std::string alias;
  std::string channel;
  SourceLocation where;
};

/// `channel name[unit] = expression` with its indented `description:` / `convention:` lines.
struct ChannelDef {
  std::string name;
  std::string unit;  ///< declared output unit ("" = none declared)
  std::string expression;
  std::string description;
  SignConvention convention = SignConvention::kNone;
  Dialect dialect = Dialect::kStandard;  ///< the dialect of the file it is in
  SourceLocation where;                  ///< the definition line
  SourceLocation expression_at;          ///< the first character of the expression
};

/// One parsed channel file (docs/channel-files.md).
struct ChannelFile {
  std::string path;
  Dialect dialect = Dialect::kStandard;
  std::vector<std::string> includes;  ///< resolved paths, relative to this file's folder
  std::vector<ConstantDef> constants;
  std::vector<AliasDef> aliases;
  std::vector<ChannelDef> channels;
};

/// Parses the text of a channel file; `path` names it in messages and resolves includes.
/// Throws FileError with file:line:column and what is expected.
[[nodiscard]] MATHCHAN_API ChannelFile parse_channel_file(std::string_view text,
                                                          const std::string& path);

/// Decides whether an include may be read: called with the included path and the path of the
/// file that includes it before the include is opened; throws an Error to refuse it.
using IncludeCheck =
    std::function<void(const std::string& include, const std::string& included_from)>;

/// Reads channel files and, recursively, their includes; returns every file once, includes
/// before the files that include them. Throws FileError for a missing file or an include cycle,
/// and whatever `check` (if given) throws for an include it refuses.
[[nodiscard]] MATHCHAN_API std::vector<ChannelFile> load_channel_files(
    const std::vector<std::string>& paths, const IncludeCheck& check = {});

}  // namespace mathchan
