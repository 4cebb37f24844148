#include "clearance/models/scas.h"

namespace clearance::models {

ClosedLoop Close(const AircraftModel& model, const Scas& scas, const ParamVector& p) {
  return scas.Close(model, model.Linearize(p), p);
}

}  // namespace clearance::models
