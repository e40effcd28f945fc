/// @file
/// @brief One -log_view stage (and event) per algorithm phase.
///
/// A phase pushes its stage and begins its event, so that -log_view reports both the
/// share of time per phase (stage summary) and call counts (event table).
#pragma once
#include <petsclog.h>

namespace tumbler {

struct LogPhase {
  PetscLogStage stage = -1;
  PetscLogEvent event = -1;

  PetscErrorCode registered(const char *stage_name, const char *event_name)
  {
    PetscFunctionBeginUser;
    PetscCall(PetscLogStageGetId(stage_name, &stage));
    if (stage < 0) PetscCall(PetscLogStageRegister(stage_name, &stage));
    PetscCall(PetscLogEventGetId(event_name, &event));
    if (event < 0) PetscCall(PetscLogEventRegister(event_name, PETSC_OBJECT_CLASSID, &event));
    PetscFunctionReturn(0);
  }
  PetscErrorCode begin() const
  {
    PetscFunctionBeginUser;
    PetscCall(PetscLogStagePush(stage));
    PetscCall(PetscLogEventBegin(event, 0, 0, 0, 0));
    PetscFunctionReturn(0);
  }
  /// Seconds spent in the phase so far on this rank (0 when logging is off).
  double seconds() const
  {
    PetscEventPerfInfo info{};
    if (stage < 0 || event < 0 || PetscLogEventGetPerfInfo(stage, event, &info)) return 0.0;
    return info.time;
  }
  PetscErrorCode end() const
  {
    PetscFunctionBeginUser;
    PetscCall(PetscLogEventEnd(event, 0, 0, 0, 0));
    PetscCall(PetscLogStagePop());
    PetscFunctionReturn(0);
  }
};

} // namespace tumbler
