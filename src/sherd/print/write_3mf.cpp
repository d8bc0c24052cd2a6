#include "sherd/print/write_3mf.h"

#include <fmt/format.h>
#include <zip.h>

#include "sherd/base/errors.h"
#include "sherd/base/xml.h"

namespace sherd {
namespace {

const char* kContentTypes =
    R"(<?xml version="1.0" encoding="UTF-8"?>
<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">
 <Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>
 <Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>
</Types>
)";

const char* kRels =
    R"(<?xml version="1.0" encoding="UTF-8"?>
<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">
 <Relationship Target="/3D/3dmodel.model" Id="rel0" Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/>
</Relationships>
)";

// Adds a file from memory; libzip copies nothing until zip_close, so `text`
// must outlive the archive.
void add(zip_t* z, const char* name, const std::string& text, const std::filesystem::path& path) {
  zip_source_t* src = zip_source_buffer(z, text.data(), text.size(), 0);
  if (!src || zip_file_add(z, name, src, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
    if (src) zip_source_free(src);
    throw OutputError(
        fmt::format("{}: cannot add {} to the 3MF: {}", path.string(), name, zip_strerror(z)));
  }
}

}  // namespace

std::string model_xml(const std::vector<PlateObject>& objects, const std::string& title) {
  std::string x;
  x += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<model unit=\"millimeter\" xml:lang=\"en-US\" "
       "xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\">\n";
  x += fmt::format(" <metadata name=\"Title\">{}</metadata>\n", xml_escape(title));
  x += " <metadata name=\"Application\">sherd</metadata>\n <resources>\n";
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const TriMesh& m = *objects[i].mesh;
    x += fmt::format("  <object id=\"{}\" name=\"{}\" type=\"model\">\n   <mesh>\n    <vertices>\n",
                     i + 1, xml_escape(objects[i].name));
    for (const Vec3& v : m.vertices)
      x += fmt::format("     <vertex x=\"{:.5f}\" y=\"{:.5f}\" z=\"{:.5f}\"/>\n", v.x, v.y, v.z);
    x += "    </vertices>\n    <triangles>\n";
    for (const auto& t : m.triangles)
      x += fmt::format("     <triangle v1=\"{}\" v2=\"{}\" v3=\"{}\"/>\n", t[0], t[1], t[2]);
    x += "    </triangles>\n   </mesh>\n  </object>\n";
  }
  x += " </resources>\n <build>\n";
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Vec3& o = objects[i].offset;
    x += fmt::format(
        "  <item objectid=\"{}\" transform=\"1 0 0 0 1 0 0 0 1 {:.5f} {:.5f} {:.5f}\"/>\n", i + 1,
        o.x, o.y, o.z);
  }
  x += " </build>\n</model>\n";
  return x;
}

void write_3mf(const std::filesystem::path& path, const std::vector<PlateObject>& objects,
               const std::string& title) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  int err = 0;
  zip_t* z = zip_open(tmp.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  if (!z) {
    zip_error_t ze;
    zip_error_init_with_code(&ze, err);
    std::string why = zip_error_strerror(&ze);
    zip_error_fini(&ze);
    throw OutputError(fmt::format("{}: cannot create the 3MF: {}", path.string(), why));
  }
  const std::string types = kContentTypes, rels = kRels, model = model_xml(objects, title);
  try {
    add(z, "[Content_Types].xml", types, path);
    add(z, "_rels/.rels", rels, path);
    add(z, "3D/3dmodel.model", model, path);
  } catch (...) {
    zip_discard(z);
    throw;
  }
  if (zip_close(z) < 0) {
    std::string why = zip_strerror(z);
    zip_discard(z);
    throw OutputError(fmt::format("{}: cannot write the 3MF: {}", path.string(), why));
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw OutputError(fmt::format("{}: cannot write the 3MF: {}", path.string(), ec.message()));
}

}  // namespace sherd
