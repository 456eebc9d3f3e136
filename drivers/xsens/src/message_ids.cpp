#include "armap/xsens/message_ids.hpp"

namespace armap::xsens::mid {

std::string_view name(std::uint8_t id) {
  switch (id) {
    case kReqDid:
      return "ReqDID";
    case kDeviceId:
      return "DeviceID";
    case kGoToMeasurement:
      return "GoToMeasurement";
    case kGoToMeasurementAck:
      return "GoToMeasurementAck";
    case kReqFirmwareRevision:
      return "ReqFirmwareRevision";
    case kFirmwareRevision:
      return "FirmwareRevision";
    case kSetSyncSettings:
      return "SetSyncSettings";
    case kSyncSettings:
      return "SyncSettings";
    case kGoToConfig:
      return "GoToConfig";
    case kGoToConfigAck:
      return "GoToConfigAck";
    case kMtData2:
      return "MTData2";
    case kWakeUp:
      return "WakeUp";
    case kWakeUpAck:
      return "WakeUpAck";
    case kReset:
      return "Reset";
    case kResetAck:
      return "ResetAck";
    case kError:
      return "Error";
    case kSetOutputConfiguration:
      return "SetOutputConfiguration";
    case kOutputConfiguration:
      return "OutputConfiguration";
    default:
      return "";
  }
}

}  // namespace armap::xsens::mid
