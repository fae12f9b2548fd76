#pragma once
// Writes mesh parts as an IFC2X3 file (ISO 10303-21, the text form BIM tools export), so the
// import tests read a house through assimp's IFC importer as users' files are read: a project,
// a site, a building and its storeys; each part one building element (its IFC type given) with
// a faceted B-rep body of its triangles, contained in a storey. assimp cannot write IFC, so the
// test writes it.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "sim/import/mesh_export.h"

namespace toponav::test::ifc {

/// One element: a part's geometry (world axes, z up, m) as an IFC entity of `type`
/// ("IFCWALL", "IFCSLAB", "IFCSTAIRFLIGHT", "IFCRAILING", …) named `name`, in storey `storey`.
struct Element {
  std::string type, name;
  int storey = 0;
  const sim::MeshPart* part = nullptr;
};

class Writer {
 public:
  /// Writes `elements` into `file` with storeys at the given elevations (m).
  static void write(const std::filesystem::path& file, const std::vector<Element>& elements,
                    const std::vector<double>& storey_elevations) {
    Writer w;
    w.body(elements, storey_elevations);
    std::ofstream f(file, std::ios::binary);
    f << "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ViewDefinition [CoordinationView]'),'2;1');\n"
      << "FILE_NAME('" << file.filename().string() << "','2026-12-24T00:00:00',('toponav'),('toponav'),"
      << "'toponav tests','toponav','');\nFILE_SCHEMA(('IFC2X3'));\nENDSEC;\nDATA;\n"
      << w.data_.str() << "ENDSEC;\nEND-ISO-10303-21;\n";
  }

 private:
  int add(const std::string& entity) {
    data_ << '#' << ++next_ << '=' << entity << ";\n";
    return next_;
  }
  static std::string ref(int id) { return "#" + std::to_string(id); }
  static std::string list(const std::vector<int>& ids) {
    std::string s = "(";
    for (size_t i = 0; i < ids.size(); ++i) s += (i ? "," : "") + ref(ids[i]);
    return s + ")";
  }
  static std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6f", v);
    return b;
  }
  /// IfcGloballyUniqueId: 22 characters of IFC's base-64 alphabet, unique per entity here.
  std::string guid() {
    static const char* kDigits = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";
    std::string g(22, '0');
    unsigned long long v = 0x9E3779B97F4A7C15ull * static_cast<unsigned long long>(++guids_);
    for (int i = 21; i >= 0 && v; --i, v >>= 6) g[static_cast<size_t>(i)] = kDigits[v & 63];
    return "'" + g + "'";
  }
  int point(const Eigen::Vector3d& p) {
    const auto key = std::make_tuple(num(p.x()), num(p.y()), num(p.z()));
    const auto it = points_.find(key);
    if (it != points_.end()) return it->second;
    const int id = add("IFCCARTESIANPOINT((" + std::get<0>(key) + "," + std::get<1>(key) + "," + std::get<2>(key) + "))");
    points_.emplace(key, id);
    return id;
  }

  void body(const std::vector<Element>& elements, const std::vector<double>& elevations) {
    const int person = add("IFCPERSON($,$,'tester',$,$,$,$,$)");
    const int org = add("IFCORGANIZATION($,'toponav',$,$,$)");
    const int po = add("IFCPERSONANDORGANIZATION(" + ref(person) + "," + ref(org) + ",$)");
    const int app = add("IFCAPPLICATION(" + ref(org) + ",'1','toponav tests','toponav')");
    owner_ = add("IFCOWNERHISTORY(" + ref(po) + "," + ref(app) + ",$,.ADDED.,$,$,$,1766534400)");
    const int metre = add("IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)");
    const int units = add("IFCUNITASSIGNMENT((" + ref(metre) + "))");
    const int origin = add("IFCCARTESIANPOINT((0.,0.,0.))");
    const int z = add("IFCDIRECTION((0.,0.,1.))"), x = add("IFCDIRECTION((1.,0.,0.))");
    const int axes = add("IFCAXIS2PLACEMENT3D(" + ref(origin) + "," + ref(z) + "," + ref(x) + ")");
    context_ = add("IFCGEOMETRICREPRESENTATIONCONTEXT($,'Model',3,1.E-05," + ref(axes) + ",$)");
    const int project = add("IFCPROJECT(" + guid() + "," + ref(owner_) + ",'house',$,$,$,$,(" + ref(context_) + ")," +
                            ref(units) + ")");
    placement_ = add("IFCLOCALPLACEMENT($," + ref(axes) + ")");
    const int site = add("IFCSITE(" + guid() + "," + ref(owner_) + ",'site',$,$," + ref(placement_) +
                         ",$,$,.ELEMENT.,$,$,$,$,$)");
    const int building = add("IFCBUILDING(" + guid() + "," + ref(owner_) + ",'house',$,$," + ref(placement_) +
                             ",$,$,.ELEMENT.,$,$,$)");
    std::vector<int> storeys;
    for (size_t i = 0; i < elevations.size(); ++i)
      storeys.push_back(add("IFCBUILDINGSTOREY(" + guid() + "," + ref(owner_) + ",'storey " + std::to_string(i) + "',$,$," +
                            ref(placement_) + ",$,$,.ELEMENT.," + num(elevations[i]) + ")"));
    add("IFCRELAGGREGATES(" + guid() + "," + ref(owner_) + ",$,$," + ref(project) + ",(" + ref(site) + "))");
    add("IFCRELAGGREGATES(" + guid() + "," + ref(owner_) + ",$,$," + ref(site) + ",(" + ref(building) + "))");
    add("IFCRELAGGREGATES(" + guid() + "," + ref(owner_) + ",$,$," + ref(building) + "," + list(storeys) + ")");
    std::vector<std::vector<int>> contained(storeys.size());
    for (const Element& e : elements) contained.at(static_cast<size_t>(e.storey)).push_back(element(e));
    for (size_t i = 0; i < storeys.size(); ++i)
      if (!contained[i].empty())
        add("IFCRELCONTAINEDINSPATIALSTRUCTURE(" + guid() + "," + ref(owner_) + ",$,$," + list(contained[i]) + "," +
            ref(storeys[i]) + ")");
  }

  int element(const Element& e) {
    const sim::TriangleMesh& m = e.part->mesh;
    std::vector<int> faces;
    for (const auto& t : m.triangles) {
      std::vector<int> corners;
      for (uint32_t v : t) corners.push_back(point(m.vertices[v].cast<double>() + e.part->offset));
      const int loop = add("IFCPOLYLOOP(" + list(corners) + ")");
      const int bound = add("IFCFACEOUTERBOUND(" + ref(loop) + ",.T.)");
      faces.push_back(add("IFCFACE((" + ref(bound) + "))"));
    }
    const int shell = add("IFCCLOSEDSHELL(" + list(faces) + ")");
    const int brep = add("IFCFACETEDBREP(" + ref(shell) + ")");
    const int rep = add("IFCSHAPEREPRESENTATION(" + ref(context_) + ",'Body','Brep',(" + ref(brep) + "))");
    const int shape = add("IFCPRODUCTDEFINITIONSHAPE($,$,(" + ref(rep) + "))");
    const std::string common = guid() + "," + ref(owner_) + ",'" + e.name + "',$,$," + ref(placement_) + "," + ref(shape) + ",$";
    if (e.type == "IFCSLAB") return add("IFCSLAB(" + common + ",.FLOOR.)");
    if (e.type == "IFCSTAIRFLIGHT") return add("IFCSTAIRFLIGHT(" + common + ",$,$,$,$)");
    if (e.type == "IFCRAILING") return add("IFCRAILING(" + common + ",.HANDRAIL.)");
    return add(e.type + "(" + common + ")");  // IFCWALL, IFCCOLUMN, IFCBUILDINGELEMENTPROXY: 8 attributes
  }

  std::ostringstream data_;
  int next_ = 0;
  unsigned long long guids_ = 0;
  int owner_ = 0, context_ = 0, placement_ = 0;
  std::map<std::tuple<std::string, std::string, std::string>, int> points_;
};

}  // namespace toponav::test::ifc
