// OpenCASCADE IGES reader for the tests: points and lines with their labels and
// name properties, straight from the loaded IGES model (no shape healing in
// between). Every exception is caught here; only C types cross step_read.h.
#include "step_read.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <IGESBasic_Name.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <IGESGeom_Line.hxx>
#include <IGESGeom_Point.hxx>
#include <Interface_Check.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <XSControl_WorkSession.hxx>
#include <Interface_CheckIterator.hxx>
#include <Standard_Failure.hxx>
#include <TCollection_HAsciiString.hxx>

extern "C" int occt_iges_entities(const char *path, occt_iges_entity **ent, int *nent, int *unit_flag, char *msg,
                                  size_t msg_size) {
  *ent = nullptr;
  *nent = 0;
  try {
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
    IGESControl_Reader reader;
    reader.SetReadVisible(false);
    if (reader.ReadFile(path) != IFSelect_RetDone) {
      std::snprintf(msg, msg_size, "%s: IGES reader failed to load the file", path);
      return -1;
    }
    Interface_CheckIterator checks = reader.WS()->ModelCheckList();
    if (checks.Status() == Interface_CheckFail) {
      std::snprintf(msg, msg_size, "%s: IGES model has failing checks", path);
      return -1;
    }
    Handle(IGESData_IGESModel) model = reader.IGESModel();
    const IGESData_GlobalSection &g = model->GlobalSection();
    *unit_flag = g.UnitFlag();
    const double to_m = g.UnitValue();
    std::vector<occt_iges_entity> out;
    for (int i = 1; i <= model->NbEntities(); i++) {
      Handle(IGESData_IGESEntity) e = model->Entity(i);
      occt_iges_entity x;
      std::memset(&x, 0, sizeof x);
      x.type = e->TypeNumber();
      x.form = e->FormNumber();
      if (x.type != 110 && x.type != 116) continue;
      if (e->HasShortLabel()) {
        TCollection_AsciiString label(e->ShortLabel()->ToCString());
        label.LeftAdjust();
        label.RightAdjust();
        std::snprintf(x.label, sizeof x.label, "%s", label.ToCString());
      }
      x.subscript = e->HasSubScriptNumber() ? e->SubScriptNumber() : -1;
      Handle(IGESBasic_Name) name = Handle(IGESBasic_Name)::DownCast(e->TypedProperty(STANDARD_TYPE(IGESBasic_Name)));
      if (!name.IsNull() && !name->Value().IsNull()) std::snprintf(x.name, sizeof x.name, "%s", name->Value()->ToCString());
      if (x.type == 116) {
        gp_Pnt p = Handle(IGESGeom_Point)::DownCast(e)->Value();
        x.p[0] = p.X() * to_m, x.p[1] = p.Y() * to_m, x.p[2] = p.Z() * to_m;
      } else {
        Handle(IGESGeom_Line) l = Handle(IGESGeom_Line)::DownCast(e);
        gp_Pnt a = l->StartPoint(), b = l->EndPoint();
        x.p[0] = a.X() * to_m, x.p[1] = a.Y() * to_m, x.p[2] = a.Z() * to_m;
        x.p[3] = b.X() * to_m, x.p[4] = b.Y() * to_m, x.p[5] = b.Z() * to_m;
      }
      out.push_back(x);
    }
    *ent = static_cast<occt_iges_entity *>(std::malloc(out.size() * sizeof(occt_iges_entity) + 1));
    if (!*ent) {
      std::snprintf(msg, msg_size, "out of memory");
      return -1;
    }
    if (!out.empty()) std::memcpy(*ent, out.data(), out.size() * sizeof(occt_iges_entity));
    *nent = (int)out.size();
    return 0;
  } catch (const Standard_Failure &e) {
    std::snprintf(msg, msg_size, "%s: OpenCASCADE: %s", path, e.GetMessageString());
  } catch (...) {
    std::snprintf(msg, msg_size, "%s: unknown exception", path);
  }
  std::free(*ent);
  *ent = nullptr;
  return -1;
}
