#include "libsim/io/xdmf.hpp"

#include <sstream>

#include "libsim/core/format.hpp"

namespace granflow::sim {

namespace {

// Attribute values in XML must not carry '&', '<' or quotes unescaped: a run
// file's name may hold them.
std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

struct Writer {
  std::ostringstream out;
  std::string h5;
  std::size_t frames = 0, n = 0;

  // Frame k of dataset `set` ([F, n] when components == 0, else [F, n, c]),
  // selecting `take` components from component `first` on.
  void slab(const std::string& set, const char* number_type, int precision, std::size_t k, std::size_t components,
            std::size_t first, std::size_t take, const char* indent) {
    const std::string N = std::to_string(n);
    const std::string F = std::to_string(frames);
    if (components == 0) {
      out << indent << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << N << "\" Type=\"HyperSlab\">\n"
          << indent << "  <DataItem Dimensions=\"3 2\" Format=\"XML\">" << k << " 0 1 1 1 " << N << "</DataItem>\n"
          << indent << "  <DataItem Dimensions=\"" << F << " " << N << "\" NumberType=\"" << number_type
          << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << h5 << ":" << set << "</DataItem>\n";
    } else {
      const std::string dims = take == 1 ? N : N + " " + std::to_string(take);
      out << indent << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << dims << "\" Type=\"HyperSlab\">\n"
          << indent << "  <DataItem Dimensions=\"3 3\" Format=\"XML\">" << k << " 0 " << first << " 1 1 1 1 " << N << " "
          << take << "</DataItem>\n"
          << indent << "  <DataItem Dimensions=\"" << F << " " << N << " " << components << "\" NumberType=\""
          << number_type << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << h5 << ":" << set
          << "</DataItem>\n";
    }
    out << indent << "</DataItem>\n";
  }

  // A per-disk attribute of frame k: the slab of `set`, as `slab` takes it,
  // inside the Attribute element that names it for ParaView.
  void attribute(const char* name, const char* attribute_type, const std::string& set, const char* number_type,
                 int precision, std::size_t k, std::size_t components, std::size_t first, std::size_t take) {
    out << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << attribute_type << "\" Center=\"Node\">\n";
    slab(set, number_type, precision, k, components, first, take, "      ");
    out << "    </Attribute>\n";
  }
};

}  // namespace

std::string xdmf_document(const FrameReader& run, const std::string& h5_reference) {
  Writer w;
  w.h5 = xml_escape(h5_reference);
  w.frames = run.frames();
  w.n = run.n();
  const std::string N = std::to_string(run.n());
  const std::size_t n_s = run.base().x.size();
  const std::string NS = std::to_string(n_s);
  auto& o = w.out;
  o << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    << "<!-- Written by granflow export: the disks of " << w.h5 << ", L = " << format_number(run.L())
    << ", units d, tau (the run file's root attribute units). Open with ParaView's XDMF reader (XDMFReader). -->\n"
    << "<Xdmf Version=\"2.0\">\n<Domain>\n<Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < run.frames(); ++k) {
    o << "<Grid Name=\"frame " << k << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
      << "  <Time Value=\"" << format_number(run.times()[k]) << "\"/>\n"
      << "  <Grid Name=\"disks\" GridType=\"Uniform\">\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << N << "\" NodesPerElement=\"1\"/>\n"
      << "    <Geometry GeometryType=\"XY\">\n";
    w.slab("/particles/all/position/value", "Float", 8, k, 2, 0, 2, "      ");
    o << "    </Geometry>\n";
    if (run.format_minor() >= 1)  // format 1.0 stored no radii
      o << "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        << "      <DataItem Dimensions=\"" << N << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << w.h5
        << ":/particles/all/radius</DataItem>\n"
        << "    </Attribute>\n";
    // ParaView pads a two-component Vector with z = 0.
    w.attribute("velocity", "Vector", "/particles/all/velocity/value", "Float", 8, k, 2, 0, 2);
    if (run.has_spin()) w.attribute("omega", "Scalar", "/particles/all/angular_velocity/value", "Float", 8, k, 0, 0, 0);
    if (run.has_angle()) w.attribute("angle", "Scalar", "/particles/all/angle/value", "Float", 8, k, 0, 0, 0);
    if (run.has_image()) w.attribute("image_x", "Scalar", "/particles/all/image/value", "Int", 4, k, 2, 0, 1);
    o << "  </Grid>\n";
    if (n_s > 0 && run.format_minor() >= 1) {
      o << "  <Grid Name=\"base\" GridType=\"Uniform\">\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << NS << "\" NodesPerElement=\"1\"/>\n"
        << "    <Geometry GeometryType=\"XY\">\n"
        << "      <DataItem Dimensions=\"" << NS << " 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << w.h5
        << ":/particles/base/position</DataItem>\n"
        << "    </Geometry>\n"
        << "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        << "      <DataItem Dimensions=\"" << NS << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << w.h5
        << ":/particles/base/radius</DataItem>\n"
        << "    </Attribute>\n"
        << "  </Grid>\n";
    }
    o << "</Grid>\n";
  }
  o << "</Grid>\n</Domain>\n</Xdmf>\n";
  return o.str();
}

}  // namespace granflow::sim
