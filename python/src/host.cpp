/// \file host.cpp
/// What the `inklearn` program does, as functions: plugins, describe, schema, validate, run,
/// bench (studies), compare, and the LASA reader. Each calls the host's own code (commands.hpp,
/// study.hpp, compare.hpp), so results and error messages are those of the CLI.
#include <iostream>
#include <sstream>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "common.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/host/commands.hpp"
#include "inklearn/host/compare.hpp"
#include "inklearn/host/lasa_data.hpp"
#include "inklearn/host/progress.hpp"
#include "inklearn/host/study.hpp"
#include "inklearn/host/version.hpp"

namespace inklearn::python {
namespace {

using Paths = std::vector<std::filesystem::path>;

// The module's folders followed by the caller's extra ones (the host adds $INKLEARN_PLUGIN_PATH).
Paths dirs_with(const Paths& extra) {
  Paths out = module_plugin_dirs();
  out.insert(out.end(), extra.begin(), extra.end());
  return out;
}

// Runs a host command that prints JSON to a stream, with the GIL released; returns the document.
template <class F>
py::object json_command(F&& command) {
  std::ostringstream out;
  {
    const py::gil_scoped_release release;
    command(out);
  }
  return to_python(nlohmann::json::parse(out.str()));
}

py::list plugins() {
  py::list out;
  for (const auto& p : registry()->plugins()) {
    py::dict d;
    d["id"] = p.descriptor->id;
    d["kind"] = kind_name(p.descriptor->kind);
    d["version"] = p.descriptor->version;
    d["summary"] = p.descriptor->summary;
    d["file"] = p.path;
    out.append(d);
  }
  return out;
}

py::list rejected_plugins() {
  py::list out;
  for (const auto& r : registry()->rejected()) {
    py::dict d;
    d["file"] = r.path;
    d["reason"] = r.reason;
    out.append(d);
  }
  return out;
}

std::string run(const std::string& config, const std::string& out, bool force, bool verbose, const Paths& plugin_path) {
  const Paths dirs = dirs_with(plugin_path);
  std::ostringstream text;
  const py::gil_scoped_release release;
  host::StreamProgress progress(std::cerr, !verbose);
  host::run_config(config, out, force, dirs, progress, text);
  return std::filesystem::absolute(out).lexically_normal().string();
}

std::string bench(const std::string& study, const std::string& out, int jobs, bool resume,
                  const std::optional<std::string>& data, std::size_t stop_after, bool verbose,
                  const Paths& plugin_path) {
  host::study::StudyOptions o;
  o.study_file = study;
  o.out = out;
  if (data) o.data = std::filesystem::path(*data);
  o.jobs = jobs;
  o.resume = resume;
  o.quiet = !verbose;
  o.stop_after = stop_after;
  o.plugin_dirs = dirs_with(plugin_path);
  std::ostringstream text, err;
  {
    const py::gil_scoped_release release;
    host::study::run_study(o, text, verbose ? std::cerr : err);
  }
  return std::filesystem::absolute(out).lexically_normal().string();
}

py::object compare(const std::string& reference, const std::string& test,
                   const std::optional<std::vector<std::string>>& metrics, const Paths& plugin_path) {
  host::CompareOptions o;
  o.reference = reference;
  o.test = test;
  if (metrics) o.metrics = *metrics;
  o.json = true;
  const Paths dirs = dirs_with(plugin_path);
  std::ostringstream notes;
  py::object doc = json_command([&](std::ostream& out) { host::compare_images(o, dirs, out, notes); });
  doc["notes"] = notes.str();
  return doc;
}

py::dict lasa_shape(const std::string& name, const std::optional<std::filesystem::path>& dir) {
  host::LasaShape shape;
  {
    const py::gil_scoped_release release;
    const std::filesystem::path folder = host::resolve_lasa_dir(
        dir ? std::optional<std::string>(dir->string()) : std::nullopt, std::filesystem::current_path());
    shape = host::read_lasa_shape(folder / (name + ".mat"));
  }
  py::dict out;
  out["name"] = shape.name;
  out["file"] = shape.file.string();
  out["dt"] = shape.dt;
  py::list demos;
  for (const auto& d : shape.demos) demos.append(py::make_tuple(d.time, d.position));
  out["demos"] = demos;
  return out;
}

}  // namespace

void bind_host(py::module_& m) {
  const auto no_dirs = Paths{};
  m.def(
      "version", [] { return std::string(host::version()); }, "The inklearn version of this build.");
  m.def(
      "git_revision", [] { return std::string(host::git_revision()); },
      "The source revision this build was made from ('' outside a git checkout).");
  m.def("plugins", &plugins, "Every loaded plugin: a list of dicts (id, kind, version, summary, file).");
  m.def("rejected_plugins", &rejected_plugins, "Every refused plugin file or folder, with the reason.");
  m.def(
      "describe",
      [](const std::string& id) {
        const Paths dirs = module_plugin_dirs();
        return json_command([&](std::ostream& out) { host::describe_plugin(id, dirs, true, out); });
      },
      py::arg("id"), "The plugin's kind, version, file and parameter table (as `inklearn describe --json`).");
  m.def(
      "schema",
      [](const std::string& name) {
        const Paths dirs = module_plugin_dirs();
        return json_command([&](std::ostream& out) { host::print_schema(name, dirs, out); });
      },
      py::arg("name"), "An embedded document schema ('config', 'fit-result', ...) or a plugin's parameter schema.");
  m.def(
      "validate",
      [](const std::filesystem::path& file, const Paths& plugin_path) {
        const Paths dirs = dirs_with(plugin_path);
        std::ostringstream out;
        const py::gil_scoped_release release;
        // A folder, refused up front with read_json_file's sentence: is_study_file used to read it
        // as a stream and fail with a bare std::ios_base::failure (a RuntimeError in Python).
        std::error_code ec;
        if (std::filesystem::is_directory(file, ec))
          throw ConfigError(file.string() + ": is a folder, not a JSON file");
        if (host::study::is_study_file(file))
          host::study::validate_study(file, dirs, out);
        else
          host::validate_file(file, "config", dirs, out);
        return out.str();
      },
      py::arg("file"), py::kw_only(), py::arg("plugin_path") = no_dirs,
      "Checks a config or a study without running it; returns the CLI's one-line summary.");
  m.def("_run", &run, py::arg("config"), py::arg("out"), py::arg("force"), py::arg("verbose"), py::arg("plugin_path"));
  m.def("_bench", &bench, py::arg("study"), py::arg("out"), py::arg("jobs"), py::arg("resume"), py::arg("data"),
        py::arg("stop_after"), py::arg("verbose"), py::arg("plugin_path"));
  m.def("_compare", &compare, py::arg("reference"), py::arg("test"), py::arg("metrics"), py::arg("plugin_path"));
  m.def("lasa_shape", &lasa_shape, py::arg("name"), py::arg("dir") = py::none(),
        "One LASA shape (e.g. 'CShape') from its .mat file: dict(name, file, dt, demos = [(time, position)]); the "
        "folder is `dir`, $INKLEARN_LASA_DIR or ../shared/data/lasa/mat above the current folder.");
}

}  // namespace inklearn::python
