// OpenCASCADE STEP reader for the tests: the assembly's components with names
// and locations, through XCAF as CAD systems built on OpenCASCADE (FreeCAD) see
// them. Every exception is caught here; only C types cross step_read.h.
#include "step_read.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <Interface_CheckIterator.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPControl_Reader.hxx>
#include <XSControl_WorkSession.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TDF_Label.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Shape.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <gp_Trsf.hxx>

static std::string label_name(const TDF_Label &label) {
  Handle(TDataStd_Name) name;
  if (!label.FindAttribute(TDataStd_Name::GetID(), name)) return "";
  TCollection_AsciiString s(name->Get());
  return s.ToCString();
}

static void copy_str(char *dst, size_t size, const std::string &src) { std::snprintf(dst, size, "%s", src.c_str()); }

extern "C" int occt_step_components(const char *path, occt_component **comp, int *ncomp, char *root_name, char *msg,
                                    size_t msg_size) {
  *comp = nullptr;
  *ncomp = 0;
  try {
    Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
    Handle(TDocStd_Document) doc;
    app->NewDocument("MDTV-XCAF", doc);
    // Ask for metres: the reader scales from the file's unit (mm) to the document's.
    XCAFDoc_DocumentTool::SetLengthUnit(doc, 1.0, UnitsMethods_LengthUnit_Meter);
    Interface_Static::SetCVal("xstep.cascade.unit", "M");
    STEPCAFControl_Reader reader;
    reader.SetNameMode(true);
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
    if (reader.ReadFile(path) != IFSelect_RetDone) {
      std::snprintf(msg, msg_size, "%s: STEP reader failed to parse the file", path);
      return -1;
    }
    // Strict: any entity the reader flags as failing (syntax, references, types) fails the read.
    Interface_CheckIterator checks = reader.Reader().WS()->ModelCheckList();
    if (checks.Status() == Interface_CheckFail) {
      std::snprintf(msg, msg_size, "%s: the STEP model has failing entity checks", path);
      return -1;
    }
    if (!reader.Transfer(doc)) {
      std::snprintf(msg, msg_size, "%s: STEP transfer into XCAF failed", path);
      return -1;
    }
    Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
    TDF_LabelSequence roots;
    shapes->GetFreeShapes(roots);
    if (roots.Length() != 1) {
      std::snprintf(msg, msg_size, "%s: %d free shapes, expected one assembly", path, roots.Length());
      return -1;
    }
    const TDF_Label root = roots.Value(1);
    if (root_name) copy_str(root_name, 128, label_name(root));
    if (!XCAFDoc_ShapeTool::IsAssembly(root)) {
      std::snprintf(msg, msg_size, "%s: the free shape is not an assembly", path);
      return -1;
    }
    TDF_LabelSequence parts;
    XCAFDoc_ShapeTool::GetComponents(root, parts, false);
    std::vector<occt_component> out(parts.Length());
    for (int i = 1; i <= parts.Length(); i++) {
      occt_component &c = out[i - 1];
      std::memset(&c, 0, sizeof c);
      const TDF_Label label = parts.Value(i);
      copy_str(c.instance, sizeof c.instance, label_name(label));
      TDF_Label ref;
      if (XCAFDoc_ShapeTool::GetReferredShape(label, ref)) {
        copy_str(c.name, sizeof c.name, label_name(ref));
        TopoDS_Shape shape = XCAFDoc_ShapeTool::GetShape(ref);
        TopTools_IndexedMapOfShape edges;
        if (!shape.IsNull()) TopExp::MapShapes(shape, TopAbs_EDGE, edges);
        c.nedges = edges.Extent();
      }
      gp_Trsf t = XCAFDoc_ShapeTool::GetLocation(label).Transformation();
      for (int r = 0; r < 3; r++)
        for (int k = 0; k < 4; k++) c.loc[r][k] = t.Value(r + 1, k + 1);
    }
    *comp = static_cast<occt_component *>(std::malloc(out.size() * sizeof(occt_component) + 1));
    if (!*comp) {
      std::snprintf(msg, msg_size, "out of memory");
      return -1;
    }
    if (!out.empty()) std::memcpy(*comp, out.data(), out.size() * sizeof(occt_component));
    *ncomp = (int)out.size();
    app->Close(doc);
    return 0;
  } catch (const Standard_Failure &e) {
    std::snprintf(msg, msg_size, "%s: OpenCASCADE: %s", path, e.GetMessageString());
  } catch (const std::exception &e) {
    std::snprintf(msg, msg_size, "%s: %s", path, e.what());
  } catch (...) {
    std::snprintf(msg, msg_size, "%s: unknown exception", path);
  }
  std::free(*comp);
  *comp = nullptr;
  return -1;
}
