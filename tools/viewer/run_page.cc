// The run page: rebuilds what a run of job.synthesis needs for display (hand spheres per pose,
// contacts, GWS samples) and writes it, with the bundled script, into one HTML page.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dexwrench/contact_model.h"
#include "dexwrench/error.h"
#include "dexwrench/gws.h"
#include "dexwrench/hand_source.h"
#include "dexwrench/kinematics.h"
#include "dexwrench/object_source.h"
#include "dexwrench/pipeline.h"
#include "dexwrench/registry.h"
#include "html.h"
#include "npy_read.h"
#include "svg_plot.h"
#include "viewer.h"
#include "viewer_assets.h"

namespace dexwrench::viewer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<float> to_floats(const std::vector<double>& xs) { return {xs.begin(), xs.end()}; }

// An array of the run folder with the shape it must have (-1: any extent).
NpyArray read_array(const std::string& dir, const std::string& name, const std::vector<std::int64_t>& shape) {
  const std::string path = (fs::path(dir) / name).string();
  if (!fs::exists(path)) throw Error(path + ": missing from the run folder");
  NpyArray a = read_npy(path);
  bool ok = a.shape.size() == shape.size();
  for (std::size_t i = 0; ok && i < shape.size(); ++i) ok = shape[i] < 0 || a.shape[i] == shape[i];
  if (!ok) {
    auto text = [](const std::vector<std::int64_t>& s) {
      std::string t = "[";
      for (std::size_t i = 0; i < s.size(); ++i) t += (i ? ", " : "") + (s[i] < 0 ? std::string("*") : std::to_string(s[i]));
      return t + "]";
    };
    throw Error(path + ": expected shape " + text(shape) + ", got " + text(a.shape));
  }
  for (double v : a.values)
    if (!std::isfinite(v)) throw Error(path + ": holds a non-finite value");
  return a;
}

// Which finger (index into `groups`) each link belongs to: the links on the chain from the root
// to one finger's contact link, and their descendants; the rest (and shared links) is the palm.
std::vector<int> link_groups(const HandModel& hand) {
  const int L = static_cast<int>(hand.links.size()), F = static_cast<int>(hand.fingers.size());
  std::vector<int> group(L, -1);  // -1 unset, F palm
  for (int f = 0; f < F; ++f)
    for (int link = hand.fingers[f].link; link > 0;) {
      group[link] = (group[link] == -1 || group[link] == f) ? f : F;
      const int joint = hand.links[link].parent_joint;
      if (joint < 0) break;
      link = hand.joints[joint].parent_link;
    }
  group[0] = F;
  for (int link = 1; link < L; ++link) {
    if (group[link] != -1) continue;
    const int joint = hand.links[link].parent_joint;
    group[link] = joint < 0 ? F : group[hand.joints[joint].parent_link];
  }
  return group;
}

// Int16 quantization of one pose's GWS samples (the page multiplies by the scale).
void append_quantized(const std::vector<float>& soa, std::int64_t K, std::vector<std::int16_t>& out, double& scale) {
  float top = 0;
  for (float v : soa) top = std::max(top, std::abs(v));
  scale = top > 0 ? top / 32767.0 : 1.0;
  for (std::int64_t k = 0; k < K; ++k)
    for (int j = 0; j < 6; ++j) out.push_back(static_cast<std::int16_t>(std::lround(soa[j * K + k] / scale)));
}

// `value` at a key of the settings, or a fallback.
template <typename T>
T setting(const json& block, const char* key, T fallback) {
  if (!block.is_object() || !block.contains(key)) return fallback;
  return block[key].get<T>();
}

// Which contacts of each pose touch (the signed distance of the finger's contact sphere within
// the threshold, as the run's metrics) and the GWS of those, sampled along K directions.
struct ContactGws {
  Directions directions;
  json touching = json::array(), count = json::array(), scale = json::array();
  std::vector<std::int16_t> values;  // quantized samples of the poses with contacts, in order
};

ContactGws contact_gws(const ContactModel& model, const Friction& friction, const HandModel& hand,
                       const std::vector<int>& fingers, const std::vector<double>& points,
                       const std::vector<double>& normals, const std::vector<double>& hand_points, std::int64_t B,
                       double touch_threshold, bool normalize, Directions u) {
  ContactGws out;
  const int m = static_cast<int>(fingers.size());
  for (std::int64_t b = 0; b < B; ++b) {
    std::vector<double> p, n;
    json row = json::array();
    for (int i = 0; i < m; ++i) {
      const double* pi = &points[3 * (m * b + i)];
      const double* ni = &normals[3 * (m * b + i)];
      const double* xi = &hand_points[3 * (m * b + i)];
      const double d[3] = {xi[0] - pi[0], xi[1] - pi[1], xi[2] - pi[2]};
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double signed_distance = d[0] * ni[0] + d[1] * ni[1] + d[2] * ni[2] > 0 ? -len : len;
      const bool touches = signed_distance - hand.fingers[fingers[i]].radius <= touch_threshold;
      row.push_back(touches ? 1 : 0);
      if (!touches) continue;
      p.insert(p.end(), pi, pi + 3);
      n.insert(n.end(), ni, ni + 3);
    }
    out.touching.push_back(row);
    double scale = 1;
    if (!p.empty()) {
      const GwsSamples g = estimate_gws(model, friction, u, p.data(), n.data(), static_cast<int>(p.size() / 3), normalize);
      append_quantized(g.points, u.count, out.values, scale);
      out.count.push_back(u.count);
    } else {
      out.count.push_back(0);
    }
    out.scale.push_back(scale);
  }
  out.directions = std::move(u);
  return out;
}

// The static SVG plots: the mean total energy per iteration (and a zoom when the first
// iterations dwarf the rest), and each energy's weighted mean where the run recorded it
// (energy_terms.npy). `caption` says which of the latter there is.
std::string energy_plots(const std::string& run_dir, const json& summary, const std::vector<double>& curve,
                         std::int64_t E, std::string& caption) {
  LinePlot plot;
  plot.title = "Mean total energy per iteration";
  plot.x_label = "iteration";
  plot.y_label = "energy";
  plot.series.push_back({"total", "#0072B2", curve});
  // When the first iterations dwarf the rest, a second plot zooms on iterations after the first 10%.
  std::string plots = line_plot_svg(plot);
  const std::size_t n_iter = curve.size(), skip = n_iter / 10;
  if (n_iter >= 20) {
    const auto [lo, hi] = std::minmax_element(curve.begin(), curve.end());
    const auto [tlo, thi] = std::minmax_element(curve.begin() + skip, curve.end());
    if (*thi - *tlo < 0.1 * (*hi - *lo)) {
      LinePlot zoom = plot;
      zoom.title = "... zoomed: iterations " + std::to_string(skip) + " to " + std::to_string(n_iter - 1);
      zoom.series[0].values.assign(curve.begin() + skip, curve.end());
      zoom.x0 = static_cast<double>(skip);
      zoom.y_scale = "linear";
      plots += line_plot_svg(zoom);
    }
  }

  // Each energy's weighted mean, where the run recorded it (energy_terms.npy: every few iterations).
  caption = "the run does not record per-term curves";
  if (E > 0 && fs::exists(fs::path(run_dir) / "energy_terms.npy") &&
      fs::exists(fs::path(run_dir) / "energy_terms_iterations.npy")) {
    const NpyArray terms = read_array(run_dir, "energy_terms.npy", {-1, E});
    const NpyArray at = read_array(run_dir, "energy_terms_iterations.npy", {terms.shape[0]});
    if (at.size() >= 2) {
      static const char* colors[] = {"#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#0072B2", "#999999"};
      LinePlot per_term;
      per_term.title = "Each energy (weighted mean over the poses)";
      per_term.x_label = "iteration";
      per_term.y_label = "weighted energy";
      per_term.x_step = at.values[1] - at.values[0];
      per_term.y_scale = "linear";
      for (std::int64_t e = 0; e < E; ++e) {
        LineSeries series{summary["energies"][e].value("type", "energy " + std::to_string(e)), colors[e % 7], {}};
        for (std::int64_t r = 0; r < terms.shape[0]; ++r) series.values.push_back(terms.values[r * E + e]);
        per_term.series.push_back(series);
      }
      plots += line_plot_svg(per_term);
      std::string legend = "<div class=\"legend\">";
      for (const auto& series : per_term.series)
        legend += "<span style=\"color:" + series.color + "\">&#9632; " + html_escape(series.label) + "</span> ";
      plots += legend + "</div>";
      caption = "each energy's weighted mean every " + std::to_string(static_cast<int>(per_term.x_step)) +
                      " iterations (energy_terms.npy)";
    }
  }

  return plots;
}

// The hand as the page draws it: finger groups, links with their group, sphere links and radii.
json hand_data(const HandModel& hand) {
  json hand_json;
  hand_json["name"] = hand.name;
  json groups = json::array();
  for (const auto& f : hand.fingers) groups.push_back(f.name);
  groups.push_back("palm");
  hand_json["groups"] = groups;
  const std::vector<int> group = link_groups(hand);
  json links = json::array(), sphere_link = json::array(), sphere_radius = json::array();
  for (std::size_t l = 0; l < hand.links.size(); ++l) links.push_back({{"name", hand.links[l].name}, {"group", group[l]}});
  for (const auto& s : hand.spheres) {
    sphere_link.push_back(s.link);
    sphere_radius.push_back(s.radius);
  }
  hand_json["links"] = links;
  hand_json["sphere_link"] = sphere_link;
  hand_json["sphere_radius"] = sphere_radius;
  return hand_json;
}

}  // namespace

static Page build_run_page(const Registry& registry, const std::string& run_dir, const RunPageOptions& o) {
  const Assets& page_assets = assets();
  if (!fs::is_directory(run_dir)) throw Error(run_dir + ": not a run folder (no such folder)");
  const std::string summary_path = (fs::path(run_dir) / "summary.json").string();
  if (!fs::exists(summary_path)) {
    // The output of several objects (object_count): its run folders are one level down.
    const fs::path index = fs::path(run_dir) / "objects.json";
    const json objects = fs::exists(index) ? read_json_file(index.string()).value("objects", json::array()) : json::array();
    if (!objects.empty() && objects[0].is_object() && objects[0].contains("folder"))
      throw Error(run_dir + ": holds the run folders of " + std::to_string(objects.size()) +
                  " objects (objects.json); name one of them, e.g. " +
                  (fs::path(run_dir) / objects[0]["folder"].get<std::string>()).string());
    throw Error(summary_path + ": missing; " + run_dir + " is not a run folder of job.synthesis");
  }
  const json summary = read_json_file(summary_path);
  if (!summary.is_object() || !summary.contains("settings") || !summary["settings"].is_object())
    throw Error(summary_path + ": settings: missing (an older run? run the pipeline again)");
  const json& settings = summary["settings"];
  for (const char* key : {"hand", "object", "task"})
    if (!settings.contains(key)) throw Error(summary_path + ": settings." + key + ": missing");
  if (!summary.contains("fingers") || !summary["fingers"].is_array())
    throw Error(summary_path + ": fingers: expected an array of finger names");
  const std::string at = summary_path + ": settings";

  // The hand, the object and the contact model, as the run built them.
  const Kinematics kin(registry.create<HandSource>(settings["hand"], at + ".hand")->load(), at + ".hand");
  const HandModel& hand = kin.model();
  const std::vector<TriangleMesh> meshes = registry.create<ObjectSource>(settings["object"], at + ".object")->meshes();
  const std::int64_t object_index = setting<std::int64_t>(settings, "object_index", 0);
  if (object_index < 0 || object_index >= static_cast<std::int64_t>(meshes.size()))
    throw Error(at + ".object_index: " + std::to_string(object_index) + " is out of range (" +
                std::to_string(meshes.size()) + " meshes)");
  const TriangleMesh& mesh = meshes[object_index];
  const std::vector<int> fingers =
      find_fingers(hand, summary["fingers"].get<std::vector<std::string>>(), summary_path + ": fingers");
  const json& task = settings["task"];
  const Friction friction{setting<double>(task, "mu", 0.5), setting<double>(task, "mu2", 0.0)};
  json contact = settings.contains("contact") ? settings["contact"] : json{{"type", "contact.pcf"}};
  contact["delta_deg"] = 0;  // the exact mapping, as the run's metrics
  const auto model = registry.create<ContactModel>(contact, at + ".contact");
  const json gws_settings = settings.value("gws", json::object());
  const bool normalize = setting<bool>(gws_settings, "normalize", true);
  const double touch_threshold = setting<double>(gws_settings, "touch_threshold", 0.005);
  const json tws = task.value("tws", json::object());

  // The run's arrays.
  const int m = static_cast<int>(fingers.size()), D = kin.q_size();
  const NpyArray poses = read_array(run_dir, "poses.npy", {-1, D});
  const std::int64_t B = poses.shape[0];
  if (B < 1) throw Error(run_dir + "/poses.npy: holds no pose");
  if (o.pose < 0 || o.pose >= B)
    throw Error("--pose: expected an index in [0, " + std::to_string(B - 1) + "], got " + std::to_string(o.pose));
  const NpyArray points = read_array(run_dir, "contact_points.npy", {B, m, 3});
  const NpyArray normals = read_array(run_dir, "contact_normals.npy", {B, m, 3});
  const std::int64_t E = summary.contains("energies") ? static_cast<std::int64_t>(summary["energies"].size()) : -1;
  const NpyArray energies = read_array(run_dir, "energies.npy", {B, E});
  const NpyArray epsilon = read_array(run_dir, "epsilon.npy", {B});
  const NpyArray epsilon_t = read_array(run_dir, "epsilon_t.npy", {B});
  const NpyArray depth = read_array(run_dir, "penetration_depth.npy", {B});
  const NpyArray curve = read_array(run_dir, "energy_per_iteration.npy", {-1});
  json total = json::array();
  if (fs::exists(fs::path(run_dir) / "total_energy.npy")) total = read_array(run_dir, "total_energy.npy", {B}).values;
  // Simulation success, where an evaluator wrote it: sim_success.npy or summary per_pose.sim_success.
  json sim = nullptr;
  if (fs::exists(fs::path(run_dir) / "sim_success.npy")) {
    sim = read_array(run_dir, "sim_success.npy", {B}).values;
  } else if (summary.contains("per_pose") && summary["per_pose"].contains("sim_success")) {
    sim = summary["per_pose"]["sim_success"];
    if (!sim.is_array() || static_cast<std::int64_t>(sim.size()) != B)
      throw Error(summary_path + ": per_pose.sim_success: expected an array of " + std::to_string(B) + " values");
  }

  // Why a pose failed in simulation, where the evaluator said (summary per_pose.sim_failure).
  json sim_failure = nullptr;
  if (summary.contains("per_pose") && summary["per_pose"].contains("sim_failure") &&
      summary["per_pose"]["sim_failure"].is_array() && static_cast<std::int64_t>(summary["per_pose"]["sim_failure"].size()) == B)
    sim_failure = summary["per_pose"]["sim_failure"];

  // Sphere centres at the grasp (and at the pregrasp and squeeze poses when present).
  const int S = kin.sphere_count();
  json pose_sets = json::object();
  std::vector<double> hand_points;
  for (const char* name : {"poses", "pregrasp", "squeeze"}) {
    const std::string file = std::string(name) + ".npy";
    if (std::string(name) != "poses" && !fs::exists(fs::path(run_dir) / file)) continue;
    const NpyArray q = std::string(name) == "poses" ? poses : read_array(run_dir, file, {B, D});
    KinematicsState state;
    kin.forward(q.values.data(), static_cast<int>(B), fingers, state);
    pose_sets[name == std::string("poses") ? "grasp" : name] = base64_floats(to_floats(state.spheres));
    if (std::string(name) == "poses") hand_points = state.contacts;
  }

  const ContactGws contacts = contact_gws(*model, friction, hand, fingers, points.values, normals.values, hand_points,
                                          B, touch_threshold, normalize, sample_directions(o.gws_samples, o.seed));
  const Directions& u = contacts.directions;
  const json &touching = contacts.touching, &gws_count = contacts.count, &gws_scale = contacts.scale;
  const std::vector<std::int16_t>& gws_values = contacts.values;

  // The page's data.
  const json hand_json = hand_data(hand);
  json finger_radius = json::array();
  for (int f : fingers) finger_radius.push_back(hand.fingers[f].radius);

  std::vector<std::int32_t> triangles(mesh.triangles.begin(), mesh.triangles.end());
  json data;
  data["version"] = 1;
  data["three"] = std::string(page_assets.three_version);
  data["run"] = {{"dir", run_dir},
                 {"name", summary.value("name", std::string(""))},
                 {"hand", hand.name},
                 {"object", mesh.name},
                 {"fingers", summary["fingers"]},
                 {"finger_radius", finger_radius},
                 {"batch", B},
                 {"energies", summary.value("energies", json::array())},
                 {"metrics", summary.value("metrics", json::object())},
                 {"optimizer", summary.value("optimizer", json::object())},
                 {"mu", friction.mu},
                 {"tws", {{"w", tws.value("w", std::vector<double>{0, 0, 0, 0, 0, 0})},
                          {"gamma_deg", tws.value("gamma_deg", 180.0)}}},
                 {"normalize", normalize},
                 {"touch_threshold", touch_threshold},
                 {"contact_model", contact.value("type", std::string("contact.pcf"))}};
  data["first_pose"] = o.pose;
  data["mesh"] = {{"vertices", base64_floats(to_floats(mesh.vertices))},
                  {"triangles", base64(triangles.data(), triangles.size() * sizeof(std::int32_t))}};
  data["hand"] = hand_json;
  data["spheres"] = pose_sets;
  data["contacts"] = {{"points", base64_floats(to_floats(points.values))},
                      {"normals", base64_floats(to_floats(normals.values))},
                      {"hand_points", base64_floats(to_floats(hand_points))},
                      {"touching", touching}};
  json energy_rows = json::array();
  for (std::int64_t b = 0; b < B; ++b)
    energy_rows.push_back(std::vector<double>(energies.values.begin() + b * energies.shape[1],
                                              energies.values.begin() + (b + 1) * energies.shape[1]));
  data["per_pose"] = {{"energies", energy_rows}, {"total_energy", total},          {"epsilon", epsilon.values},
                      {"epsilon_t", epsilon_t.values}, {"penetration_m", depth.values}, {"sim_success", sim},
                      {"sim_failure", sim_failure}};
  data["gws"] = {{"samples", u.count},
                 {"count", gws_count},
                 {"scale", gws_scale},
                 {"values", base64(gws_values.data(), gws_values.size() * sizeof(std::int16_t))}};

  std::string terms_caption;
  const std::string plots = energy_plots(run_dir, summary, curve.values, E, terms_caption);

  // Inputs first, so that a broken run folder is reported as such even in a build without the bundle.
  if (!page_assets.unavailable.empty())
    throw Error("view: this build has no viewer script (three.js bundle): " + std::string(page_assets.unavailable));
  const std::string name = summary.value("name", fs::path(run_dir).filename().string());
  std::string html = "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                     "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
                     "<title>dexwrench view: " + html_escape(name) + "</title><style>" +
                     std::string(page_assets.style) + "</style></head>\n<body data-rendered=\"0\">\n";
  html += "<header><h1>" + html_escape(name) + "</h1><div id=\"run-info\" class=\"sub\">" +
          html_escape(hand.name + " on " + mesh.name + ", " + std::to_string(B) + " poses, run folder " + run_dir) +
          "</div></header>\n";
  html += "<noscript><p class=\"error\">This page draws with JavaScript and WebGL; enable JavaScript.</p></noscript>\n";
  html += "<main id=\"app\"></main>\n";
  html += "<section id=\"plots\"><div id=\"energy-plot\">" + plots +
          "<div class=\"caption\">The weighted sum of the energies, averaged over the poses, at each iteration "
          "(energy_per_iteration.npy); " + terms_caption + ". Per-energy values of the "
          "final poses are in the pose table above.</div></div></section>\n";
  html += "<script id=\"dw-data\" type=\"application/json\">" + script_safe_json(data.dump()) + "</script>\n";
  html += "<script>" + std::string(page_assets.script) + "</script>\n</body></html>\n";

  std::int64_t touching_poses = 0;
  for (const auto& c : gws_count) touching_poses += c.get<std::int64_t>() > 0;
  return {html, std::to_string(B) + " poses of " + hand.name + " on " + mesh.name + " (" + std::to_string(S) +
                    " spheres, " + std::to_string(touching_poses) + " poses with contacts, K = " +
                    std::to_string(u.count) + ")"};
}

// Values of the wrong JSON type in summary.json (the run checked its settings, so this is rare).
Page run_page(const Registry& registry, const std::string& run_dir, const RunPageOptions& o) {
  try {
    return build_run_page(registry, run_dir, o);
  } catch (const nlohmann::json::exception& e) {
    throw Error((fs::path(run_dir) / "summary.json").string() + ": unexpected content: " + e.what());
  }
}

}  // namespace dexwrench::viewer
