// The manual page and the bash completion, both made from the command's own
// option tree, so that they never fall behind it: `scenetree manual` (roff)
// and `scenetree completion bash`. The build writes both and installs them.
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <scenetree/core/error.hpp>

#include "builtin_files.hpp"
#include "commands.hpp"

namespace scenetree::cli {
namespace {

std::vector<CLI::App*> subcommands_of(const CLI::App& app) {
  std::vector<CLI::App*> out;
  for (CLI::App* sub : const_cast<CLI::App&>(app).get_subcommands([](CLI::App*) { return true; }))
    if (!sub->get_group().empty()) out.push_back(sub);  // hidden ones have no group
  return out;
}

// roff: a backslash and a leading dot or quote would be read as requests.
std::string roff(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\\')
      out += "\\e";
    else if (c == '-')
      out += "\\-";
    else
      out += c;
  }
  if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out = "\\&" + out;
  return out;
}

// "TEXT:{kdtree,quadtree}=kdtree" -> {"kdtree", "quadtree"}.
std::vector<std::string> choices_of(const CLI::Option& option) {
  const std::string type = option.get_type_name();
  const auto open = type.find('{');
  const auto close = type.find('}', open == std::string::npos ? 0 : open);
  std::vector<std::string> out;
  if (open == std::string::npos || close == std::string::npos) return out;
  std::stringstream list(type.substr(open + 1, close - open - 1));
  for (std::string item; std::getline(list, item, ',');) out.push_back(item);
  return out;
}

std::string option_names(const CLI::Option& option) {
  std::string names;
  for (const std::string& s : option.get_snames()) names += (names.empty() ? "-" : ", -") + s;
  for (const std::string& l : option.get_lnames()) names += (names.empty() ? "--" : ", --") + l;
  return names;
}

void man_section(std::ostream& out, const CLI::App& app, const std::string& path) {
  out << ".SS \"scenetree " << roff(path) << "\"\n" << roff(app.get_description()) << "\n";
  std::string positionals;
  for (const CLI::Option* o : app.get_options())
    if (o->get_positional()) positionals += " " + o->get_name();
  if (!positionals.empty())
    out << ".br\n\\fBscenetree " << roff(path) << "\\fR" << roff(positionals) << "\n";
  for (const CLI::Option* o : app.get_options()) {
    const std::string names = o->get_positional() ? o->get_name() : option_names(*o);
    if (names.empty() || names == "-h, --help") continue;
    out << ".TP\n.B " << roff(names) << "\n" << roff(o->get_description()) << "\n";
  }
  for (CLI::App* sub : subcommands_of(app)) man_section(out, *sub, path + " " + sub->get_name());
}

std::vector<std::string> exercise_ids() {
  std::vector<std::string> ids;
  for (const BuiltinFile& f : builtin_files()) {
    const std::string path(f.path);
    if (path.find('/') != std::string::npos || path == "catalogue.json") continue;
    if (path.size() > 5 && path.ends_with(".json")) ids.push_back(path.substr(0, path.size() - 5));
  }
  return ids;
}

// One case of the completion: the words after `scenetree` that name this
// subcommand, what may follow them, and the values of its options.
void completion_cases(std::ostream& out, const CLI::App& app, const std::string& path,
                      std::set<std::string>& value_cases) {
  std::string subs, opts;
  bool takes_exercise = false;
  for (CLI::App* sub : subcommands_of(app)) subs += (subs.empty() ? "" : " ") + sub->get_name();
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_positional()) {
      takes_exercise |= o->get_name() == "EXERCISE";
      continue;
    }
    for (const std::string& l : o->get_lnames()) opts += (opts.empty() ? "--" : " --") + l;
    for (const std::string& sn : o->get_snames()) opts += (opts.empty() ? "-" : " -") + sn;
    const std::vector<std::string> choices = choices_of(*o);
    if (choices.empty()) continue;
    std::string list;
    for (const std::string& c : choices) list += (list.empty() ? "" : " ") + c;
    for (const std::string& l : o->get_lnames())
      value_cases.insert("--" + l + ") values=\"" + list + "\" ;;");
  }
  out << "    \"" << path << "\") subs=\"" << subs << "\" opts=\"" << opts << "\""
      << (takes_exercise ? " exercises=1" : "") << " ;;\n";
  for (CLI::App* sub : subcommands_of(app))
    completion_cases(out, *sub, path.empty() ? sub->get_name() : path + " " + sub->get_name(),
                     value_cases);
}

}  // namespace

std::string manual_page(const CLI::App& root, const std::string& version) {
  std::ostringstream out;
  out << ".TH SCENETREE 1 \"\" \"scenetree " << roff(version) << "\" \"User Commands\"\n"
      << ".SH NAME\nscenetree \\- " << roff("scene representation in 2D, step by step") << "\n"
      << ".SH SYNOPSIS\n\\fBscenetree\\fR \\fICOMMAND\\fR [\\fIOPTIONS\\fR] [\\fIFILES\\fR]\n"
      << ".SH DESCRIPTION\n"
      << roff(
             "Builds the structures of a computer-graphics lecture on scene representation "
             "(kD-tree, quadtree, bounding-volume hierarchy, grid, BSP tree, bounding volumes, "
             "scene graphs), traces ray traversals and scene-graph evaluations step by step, "
             "draws every step as SVG, PDF or PNG and as a page that plays in a browser, and "
             "grades students' solutions of the lecture's exercises.")
      << "\n.SH COMMANDS\n";
  for (CLI::App* sub : subcommands_of(root)) man_section(out, *sub, sub->get_name());
  out << ".SH EXIT STATUS\n.TP\n.B 0\ndone\n.TP\n.B 1\n"
      << roff("the environment failed (a file could not be written, out of memory)")
      << "\n.TP\n.B 2\n"
      << roff(
             "bad input: one line on standard error names the file and the JSON pointer or the "
             "line and column")
      << "\n.SH EXAMPLES\n.nf\nscenetree demo\nscenetree exercise sheet KD1 \\-o kd1.pdf\n"
      << "scenetree grade KD1 alice.txt \\-o reports\n.fi\n"
      << ".SH SEE ALSO\n"
      << roff(
             "The documentation in /usr/share/doc/scenetree (formats, algorithms, grading, "
             "Beamer).")
      << "\n";
  return out.str();
}

std::string bash_completion(const CLI::App& root) {
  std::ostringstream cases;
  std::set<std::string> value_cases;
  completion_cases(cases, root, "", value_cases);
  std::string ids;
  for (const std::string& id : exercise_ids()) ids += (ids.empty() ? "" : " ") + id;
  std::ostringstream out;
  out << "# bash completion of scenetree (made by `scenetree completion bash`)\n"
      << "_scenetree() {\n"
      << "  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}\n"
      << "  local path=\"\" i next subs= opts= exercises=0 values=\n"
      << "  # The subcommands named so far.\n"
      << "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
      << "    next=${path:+$path }${COMP_WORDS[i]}\n"
      << "    case \" $(_scenetree_paths) \" in *\" ${next// /:} \"*) path=$next ;; esac\n"
      << "  done\n"
      << "  # An option's value: its choices, else a file.\n"
      << "  case \"$prev\" in\n";
  for (const std::string& v : value_cases) out << "    " << v << "\n";
  out << "  esac\n"
      << "  if [[ -n $values ]]; then\n"
      << "    mapfile -t COMPREPLY < <(compgen -W \"$values\" -- \"$cur\")\n"
      << "    return\n"
      << "  fi\n"
      << "  case \"$path\" in\n"
      << cases.str() << "  esac\n"
      << "  if [[ $cur == -* ]]; then\n"
      << "    mapfile -t COMPREPLY < <(compgen -W \"$opts --help\" -- \"$cur\")\n"
      << "  elif [[ -n $subs ]]; then\n"
      << "    mapfile -t COMPREPLY < <(compgen -W \"$subs\" -- \"$cur\")\n"
      << "  elif [[ $exercises == 1 ]]; then\n"
      << "    mapfile -t COMPREPLY < <(compgen -W \"" << ids
      << "\" -- \"$cur\"; compgen -f -- \"$cur\")\n"
      << "  else\n"
      << "    mapfile -t COMPREPLY < <(compgen -f -- \"$cur\")\n"
      << "  fi\n"
      << "}\n"
      << "_scenetree_paths() {\n  echo \"";
  // Every subcommand path, words joined by ':' (one shell word each).
  std::string paths;
  std::vector<std::pair<const CLI::App*, std::string>> todo{{&root, ""}};
  while (!todo.empty()) {
    const auto [app, path] = todo.back();
    todo.pop_back();
    for (CLI::App* sub : subcommands_of(*app)) {
      const std::string p = path.empty() ? sub->get_name() : path + ":" + sub->get_name();
      paths += (paths.empty() ? "" : " ") + p;
      todo.push_back({sub, p});
    }
  }
  out << paths << "\"\n}\n"
      << "complete -o filenames -F _scenetree scenetree\n";
  return out.str();
}

Run register_manual(CLI::App& app, const CLI::App& root, const std::string& version) {
  app.group("");  // not listed in --help: the build and the package use it
  return [&root, version] {
    std::cout << manual_page(root, version);
    return 0;
  };
}

Run register_completion(CLI::App& app, const CLI::App& root) {
  // The option writes into `shell` when the command line is parsed: the
  // returned function keeps it alive until then.
  auto shell = std::make_shared<std::string>();
  app.add_option("SHELL", *shell, "The shell (bash)")->required()->check(CLI::IsMember({"bash"}));
  return [&root, shell] {
    std::cout << bash_completion(root);
    return 0;
  };
}

}  // namespace scenetree::cli
