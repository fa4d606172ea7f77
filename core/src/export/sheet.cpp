// SPDX-License-Identifier: GPL-3.0-or-later
// The assembly sheet: parts to print, bill of materials, steps from the core outwards with pictures, wiring.

#include "recolab/export/sheet.hpp"

#include <cmath>
#include <iomanip>
#include <map>
#include <numbers>
#include <sstream>

#include "recolab/body/geometry.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/json.hpp"
#include "recolab/common/text.hpp"
#include "recolab/export/picture.hpp"

namespace recolab::exporter {

namespace {

using body::PartType;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr int kPictureWidth = 560, kPictureHeight = 420, kPictureMargin = 12;
constexpr double kSlotHalfMm = 17.0;   // half the 34 mm slot plate
constexpr double kArrowMm = 22.0;      // the orientation arrow's length
constexpr double kMaxStepScale = 4.0;  // px per mm in step pictures
const Vector3d kPlacedRgb{0.72, 0.72, 0.72};
const Vector3d kServoRgb{0.35, 0.35, 0.38};
const Vector3d kNewRgb{1.0, 0.55, 0.1};
const Vector3d kNewServoRgb{0.7, 0.35, 0.05};

std::string html(const std::string& s) {
  return escapeMarkup(s);
}

std::string spaced(std::string_view name) {  // "active_hinge" -> "active hinge"
  std::string s(name);
  for (char& c : s) c = c == '_' ? ' ' : c;
  return s;
}

// The robot-frame axis closest to `d`, named for the bench (robot +x is its front).
std::string facing(const Vector3d& d) {
  static const std::pair<Vector3d, const char*> axes[] = {
      {Vector3d::UnitX(), "+x (forward)"}, {-Vector3d::UnitX(), "−x (backward)"},
      {Vector3d::UnitY(), "+y (left)"},    {-Vector3d::UnitY(), "−y (right)"},
      {Vector3d::UnitZ(), "+z (up)"},      {-Vector3d::UnitZ(), "−z (down)"}};
  const auto* best = &axes[0];
  for (const auto& a : axes)
    if (a.first.dot(d) > best->first.dot(d)) best = &a;
  return best->second;
}

std::string stepFile(int number) {
  std::ostringstream s;
  s << "step-" << std::setw(2) << std::setfill('0') << number << ".svg";
  return s.str();
}

std::string pieceLabel(const PrintedPiece& p) {
  std::string s = std::string(body::partSpec(p.type).name);
  if (!p.piece.empty()) s += " " + p.piece + " piece";
  s += " (" + std::string(pieceSourceName(p.source)) + (p.design.empty() ? "" : " " + p.design) + ")";
  return s;
}

}  // namespace

AssemblySheet assemblySheet(const robot::Robot& robot, const std::string& name,
                            const std::vector<PrintedPiece>& pieces, const ArduinoOptions& arduino,
                            const FirmwareSize& firmware) {
  AssemblySheet sheet;
  sheet.name = name;
  sheet.arduino = arduino;
  sheet.firmware = firmware;
  sheet.bom = billOfMaterials(robot, name, pieces);
  sheet.electronics = coreElectronicsFit();

  // Parts to print: identical pieces together (a design's file, a generated piece's type and volume).
  std::map<std::string, std::size_t> groupOf;
  for (const auto& p : pieces) {
    const PrintEstimate e = estimatePrint(p.mesh);
    const std::string key = pieceLabel(p) + "|" + formatFixed(e.volumeMm3, 1);
    auto [it, fresh] = groupOf.try_emplace(key, sheet.prints.size());
    if (fresh) sheet.prints.push_back({pieceLabel(p), {}, e});
    sheet.prints[it->second].files.push_back(p.fileName(name));
  }

  // Pins: the sketch's own assignment.
  const PinAssignment pins = assignPins(robot, arduino.pins);
  std::map<std::string, std::string> pinOf;
  std::map<std::string, double> trimOf;
  for (std::size_t i = 0; i < pins.servos.size(); ++i) {
    pinOf[pins.servos[i].partId] = "D" + std::to_string(pins.servos[i].pin);
    trimOf[pins.servos[i].partId] = servoTrimUs(arduino, i);
  }
  for (const auto& s : pins.sensors) pinOf[s.partId] = "A" + std::to_string(s.channel);

  const body::Assembly assembly = body::assemble(robot.body);
  for (const auto& part : assembly.parts) {
    AssemblyStep step;
    step.number = part.index + 1;
    step.partId = part.node->id;
    step.type = part.node->type;
    step.orientation = part.node->orientation;
    if (part.parentIndex >= 0) {
      const auto& parent = assembly.parts[static_cast<std::size_t>(part.parentIndex)];
      step.parentId = parent.node->id;
      step.parentSlot = part.node->parentSlot;
      const Isometry3d slot =
          parent.pose * parent.geometry.childSlots.at(static_cast<std::size_t>(part.node->parentSlot));
      step.slotFacing = facing(slot.linear().col(0));
      // Turned about the axis pointing into the parent (the slot's −x), as orientations count.
      const Eigen::Matrix3d rel = slot.linear().transpose() * part.pose.linear();
      const double quarter = -std::atan2(rel(2, 1), rel(1, 1)) / (std::numbers::pi / 2);
      step.turn = ((static_cast<int>(std::lround(quarter)) % 4) + 4) % 4;
    }
    if (step.type == PartType::ActiveHinge) {
      step.neutralOutput = servoNeutralOutput(arduino);
      step.neutralAngleDeg = servoAngleDeg(*step.neutralOutput, arduino);
      step.neutralPulseUs = servoPulseUs(*step.neutralAngleDeg, trimOf[step.partId]);
    }
    if (const auto it = pinOf.find(step.partId); it != pinOf.end()) step.pin = it->second;
    step.picture = stepFile(step.number);
    sheet.steps.push_back(std::move(step));
  }

  for (const auto& s : pins.servos) {
    std::string kind = "servo signal";
    for (const auto& st : sheet.steps)
      if (st.partId == s.partId) kind = spaced(body::partSpec(st.type).name) + " servo (signal wire)";
    sheet.wiring.push_back({s.partId, kind, "D" + std::to_string(s.pin)});
  }
  for (const auto& s : pins.sensors) {
    sheet.wiring.push_back(
        {s.partId, std::string(s.type == PartType::LightSensor ? "light" : "IR") + " sensor (output)",
         "A" + std::to_string(s.channel)});
  }
  if (robot.body.root.type == PartType::Core) {  // CoreNoImu has no IMU
    sheet.wiring.push_back({robot.body.root.id, "MPU-6050 SDA", "D" + std::to_string(kI2cSdaPin)});
    sheet.wiring.push_back({robot.body.root.id, "MPU-6050 SCL", "D" + std::to_string(kI2cSclPin)});
  }
  return sheet;
}

namespace {

struct Scene {
  std::vector<NamedMesh> objects;                      // placedPieceMeshes
  std::map<std::string, std::vector<std::size_t>> of;  // part id -> its objects (printed part, servo)
  View view;
};

Scene scene(const body::Body& body, const std::vector<PrintedPiece>& pieces, const CadOptions& cad) {
  Scene s;
  s.objects = placedPieceMeshes(body, pieces, cad);
  std::vector<Vector3d> all;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const std::string& n = s.objects[i].name;
    const bool servo = n.size() > 6 && n.compare(n.size() - 6, 6, "-servo") == 0;
    s.of[servo ? n.substr(0, n.size() - 6) : n].push_back(i);
    for (const auto& v : s.objects[i].mesh.vertices) all.push_back(v);
  }
  s.view = fitView(all, kPictureWidth, kPictureHeight, kPictureMargin);
  return s;
}

bool isServoObject(const NamedMesh& m) {
  return m.name.size() > 6 && m.name.compare(m.name.size() - 6, 6, "-servo") == 0;
}

std::string stepPicture(const Scene& sc, const body::Assembly& assembly, std::size_t k,
                        const std::string& title) {
  std::vector<PictureObject> objects;
  for (std::size_t j = 0; j <= k; ++j) {
    const auto it = sc.of.find(assembly.parts[j].node->id);
    if (it == sc.of.end()) continue;
    for (std::size_t o : it->second) {
      const bool servo = isServoObject(sc.objects[o]);
      objects.push_back({&sc.objects[o].mesh,
                         j == k ? (servo ? kNewServoRgb : kNewRgb) : (servo ? kServoRgb : kPlacedRgb),
                         j == k ? "new" : "", j != k});
    }
  }
  std::vector<PictureLine> lines;
  const auto& part = assembly.parts[k];
  if (part.parentIndex >= 0) {
    const auto& parent = assembly.parts[static_cast<std::size_t>(part.parentIndex)];
    Isometry3d slot =
        parent.pose * parent.geometry.childSlots.at(static_cast<std::size_t>(part.node->parentSlot));
    slot.translation() *= kMillimetresPerMetre;
    PictureLine outline;
    for (const auto& [y, z] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
      outline.points.push_back(slot * Vector3d(0, y * kSlotHalfMm, z * kSlotHalfMm));
    outline.closed = true;
    outline.cssClass = "slot";
    lines.push_back(outline);
    Isometry3d pose = part.pose;
    pose.translation() *= kMillimetresPerMetre;
    PictureLine arrow;
    arrow.cssClass = "orientation";
    arrow.stroke = "#0050d0";
    const Vector3d from = pose.translation(), to = from + kArrowMm * pose.linear().col(2);
    const Vector3d side = 0.25 * kArrowMm * pose.linear().col(1),
                   back = -0.3 * kArrowMm * pose.linear().col(2);
    arrow.points = {from, to, to + back + side, to, to + back - side};
    lines.push_back(arrow);
  }
  // Framed on what is built so far (the whole robot's view would leave the first steps tiny), at most
  // kMaxStepScale px per mm.
  std::vector<Vector3d> shown;
  for (const auto& o : objects)
    for (const auto& v : o.mesh->vertices) shown.push_back(v);
  View view = fitView(shown, kPictureWidth, kPictureHeight, kPictureMargin);
  if (view.scale > kMaxStepScale) {
    const double k0 = kMaxStepScale / view.scale;
    view.offset = view.offset * k0 + (1.0 - k0) * Eigen::Vector2d(kPictureMargin, kPictureMargin);
    view.scale = kMaxStepScale;
    view.widthPx =
        static_cast<int>(std::ceil((view.widthPx - 2.0 * kPictureMargin) * k0 + 2.0 * kPictureMargin));
    view.heightPx =
        static_cast<int>(std::ceil((view.heightPx - 2.0 * kPictureMargin) * k0 + 2.0 * kPictureMargin));
  }
  return renderSvg(view, objects, lines, title);
}

std::string overallPicture(const Scene& sc, const std::string& title) {
  std::vector<PictureObject> objects;
  for (const auto& o : sc.objects)
    objects.push_back({&o.mesh, isServoObject(o) ? kServoRgb : kPlacedRgb, ""});
  return renderSvg(sc.view, objects, {}, title);
}

const char* const kCss =
    R"(body{font-family:sans-serif;max-width:980px;margin:1em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:.5em 0 1em}td,th{border:1px solid #bbb;padding:3px 7px;text-align:left;vertical-align:top}
th{background:#eee}td.n{text-align:right}.step{border-top:2px solid #ccc;padding-top:.5em;margin-top:1em}
.step img{border:1px solid #ddd}.pin{font-weight:bold;font-family:monospace}.note{color:#555;font-size:90%}
)";

std::string section(const std::string& id, const std::string& title) {
  return "<h2 id=\"" + id + "\">" + html(title) + "</h2>\n";
}

}  // namespace

SheetFiles writeSheet(const std::filesystem::path& dir, const robot::Robot& robot, const AssemblySheet& sheet,
                      const std::vector<PrintedPiece>& pieces, const CadOptions& cad) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    throw Error("sheet: '" + dir.string() + "' exists and is not a directory (give a directory for --sheet)");
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("sheet: cannot create directory '" + dir.string() + "': " + ec.message());

  SheetFiles files;
  const body::Assembly assembly = body::assemble(robot.body);
  const Scene sc = scene(robot.body, pieces, cad);
  files.pictures.push_back(dir / "robot.svg");
  writeTextFile(files.pictures.back(), overallPicture(sc, sheet.name + ": the assembled robot"));
  for (std::size_t k = 0; k < assembly.parts.size(); ++k) {
    const auto& st = sheet.steps.at(k);
    files.pictures.push_back(dir / st.picture);
    writeTextFile(files.pictures.back(),
                  stepPicture(sc, assembly, k, "step " + std::to_string(st.number) + ": " + st.partId));
  }

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>Assembly sheet: "
    << html(sheet.name) << "</title>\n<style>" << kCss
    << "</style>\n</head>\n<body>\n<h1>Assembly sheet: " << html(sheet.name) << "</h1>\n<p>"
    << sheet.bom.parts << " parts (" << sheet.bom.servos << " servos, " << sheet.bom.sensors << " sensors), "
    << formatFixed(sheet.bom.totalMassG, 1)
    << " g as simulated. Written by ReCoLab's <code>recolab-cli export --sheet</code>; the printed files are "
       "the "
       "ones <code>--stl</code> writes, the pins those of the sketch <code>--arduino</code> writes.</p>\n"
    << "<p><img src=\"robot.svg\" alt=\"the assembled robot\"></p>\n"
    << "<p><a href=\"#print\">Parts to print</a> · <a href=\"#bom\">Bill of materials</a> · <a "
       "href=\"#core\">Electronics in the core</a> · <a href=\"#steps\">Assembly</a> · <a "
       "href=\"#wiring\">Wiring</a> "
       "· <a href=\"#firmware\">Firmware</a></p>\n";

  // Parts to print.
  h << section("print", "Parts to print");
  double totalMass = 0, totalMinutes = 0;
  int totalPieces = 0;
  h << "<table>\n<tr><th>piece</th><th>count</th><th>files</th><th>volume (cm³)</th><th>plastic per piece "
       "(g)</th><th>time per piece (h:mm)</th></tr>\n";
  auto hm = [](double minutes) {
    const long m = std::lround(minutes);
    std::ostringstream s;
    s << m / 60 << ':' << std::setw(2) << std::setfill('0') << m % 60;
    return s.str();
  };
  for (const auto& g : sheet.prints) {
    std::string list;
    for (const auto& f : g.files) list += (list.empty() ? "" : "<br>") + html(f);
    h << "<tr><td>" << html(g.what) << "</td><td class=\"n\">" << g.count() << "</td><td>" << list
      << "</td><td class=\"n\">" << formatFixed(g.each.volumeMm3 / kCubicMmPerCm3, 2)
      << "</td><td class=\"n\">" << formatFixed(g.each.massG, 1) << "</td><td class=\"n\">"
      << hm(g.each.minutes) << "</td></tr>\n";
    totalMass += g.count() * g.each.massG;
    totalMinutes += g.count() * g.each.minutes;
    totalPieces += g.count();
  }
  h << "<tr><th>total</th><th class=\"n\">" << totalPieces << "</th><th></th><th class=\"n\">"
    << formatFixed(sheet.bom.printVolumeCm3, 2) << "</th><th class=\"n\">" << formatFixed(totalMass, 1)
    << "</th><th class=\"n\">" << hm(totalMinutes)
    << "</th></tr>\n</table>\n<p class=\"note\">Estimates: " << html(describe(kPrintAssumptions))
    << ". Each file is in millimetres, in its print orientation (flat face on the bed).</p>\n";

  // Bill of materials (the same lines as --bom).
  h << section("bom", "Bill of materials");
  h << "<table>\n<tr><th>category</th><th>item</th><th>quantity</th><th>notes</th></tr>\n";
  for (const auto& l : sheet.bom.lines) {
    if (l.category == "print") continue;  // listed above
    h << "<tr><td>" << html(l.category) << "</td><td>" << html(l.item) << "</td><td class=\"n\">"
      << l.quantity << "</td><td>" << html(l.notes) << "</td></tr>\n";
  }
  h << "</table>\n";

  h << section("core", "Electronics in the core") << "<p>" << html(sheet.electronics.statement)
    << "</p>\n<table>\n"
    << "<tr><th>component</th><th>size (mm)</th><th>fits in the core</th><th>size from</th></tr>\n";
  for (const auto& [c, ok] : sheet.electronics.components) {
    h << "<tr><td>" << html(c.name) << "</td><td>" << formatFixed(c.sizeMm.x(), 1) << " × "
      << formatFixed(c.sizeMm.y(), 1) << " × " << formatFixed(c.sizeMm.z(), 1) << "</td><td>"
      << (ok ? "yes" : "no") << "</td><td>" << html(c.source) << "</td></tr>\n";
  }
  h << "</table>\n";

  // Steps.
  h << section("steps", "Assembly, from the core outwards")
    << "<p>One step per part, parents before children. In each picture the parts already mounted are grey, "
       "the "
       "part of the step is orange (its servo darker), the red square is the slot plate it mounts on and the "
       "blue "
       "arrow is the part's +z axis (its top when the orientation is 0). Orientation n turns the part by n × "
       "90° "
       "about the slot's axis, as in the robot file.</p>\n";
  for (const auto& st : sheet.steps) {
    h << "<div class=\"step\" id=\"step-" << st.number << "\">\n<h3>Step " << st.number << ": "
      << spaced(body::partSpec(st.type).name) << " <code>" << html(st.partId) << "</code></h3>\n<ul>\n";
    if (st.parentId.empty()) {
      h << "<li>Start with the core: it stays at the robot's origin, +x forward, +z up.</li>\n";
    } else {
      h << "<li>Mount on <b>slot " << st.parentSlot << "</b> of <code>" << html(st.parentId)
        << "</code>, the face "
        << "pointing " << html(st.slotFacing) << ", in <b>orientation " << st.orientation << "</b> ("
        << st.orientation * 90 << "° about the slot's axis)";
      if (st.turn != st.orientation)
        h << "; as built it is turned " << st.turn * 90
          << "° (RoboGen's planar build keeps a fixed brick level with the core and a bar bending in the "
             "robot's plane, whatever the file's orientation): mount it as pictured";
      h << ".</li>\n";
    }
    if (st.neutralPulseUs) {
      h << "<li>Before mounting the horn: set the servo to its <b>neutral position</b>, a pulse of <b>"
        << formatFixed(*st.neutralPulseUs, 0) << " µs</b> (network output "
        << formatFixed(*st.neutralOutput, 3) << ", angle " << formatFixed(*st.neutralAngleDeg, 1)
        << "°: the joint's zero in the simulator, the hinge straight); <code>make NEUTRAL=1 upload</code> in "
           "the "
           "sketch directory flashes a sketch that holds every servo there.</li>\n";
    }
    if (!st.pin.empty()) {
      h << "<li>Connect to board pin <span class=\"pin\">" << html(st.pin) << "</span>.</li>\n";
    }
    h << "</ul>\n<img src=\"" << html(st.picture) << "\" alt=\"step " << st.number << "\">\n</div>\n";
  }

  h << section("wiring", "Wiring (Arduino Leonardo)")
    << "<table>\n<tr><th>part</th><th>wire</th><th>board pin</th></tr>\n";
  for (const auto& w : sheet.wiring) {
    h << "<tr><td><code>" << html(w.partId) << "</code></td><td>" << html(w.what) << "</td><td class=\"pin\">"
      << html(w.pin) << "</td></tr>\n";
  }
  h << "</table>\n<p class=\"note\">Servo power (red) and ground (brown/black) go to the battery, not to the "
       "board's 5 V pin; join the battery's ground to the board's GND. The IMU takes 5 V and GND from the "
       "board. "
       "Sensors: signal to the pin above, power from the board's 5 V and GND.</p>\n";

  h << section("firmware", "Firmware")
    << "<p>Sketch for the Arduino Leonardo: " << html(sheet.firmware.describe()) << ". Control rate "
    << formatFixed(sheet.arduino.actuationHz, 2) << " Hz, servo range ±"
    << formatFixed(sheet.arduino.servoRangeDeg, 1) << "°.</p>\n</body>\n</html>\n";
  files.index = dir / "index.html";
  writeTextFile(files.index, h.str());
  return files;
}

}  // namespace recolab::exporter
