#include "armap/xsens/data_id.hpp"

namespace armap::xsens {

std::string_view data_type_name(std::uint16_t type) {
  switch (type) {
    case data_type::kTemperature:
      return "Temperature";
    case data_type::kUtcTime:
      return "UtcTime";
    case data_type::kPacketCounter:
      return "PacketCounter";
    case data_type::kItow:
      return "Itow";
    case data_type::kSampleTimeFine:
      return "SampleTimeFine";
    case data_type::kSampleTimeCoarse:
      return "SampleTimeCoarse";
    case data_type::kQuaternion:
      return "Quaternion";
    case data_type::kRotationMatrix:
      return "RotationMatrix";
    case data_type::kEulerAngles:
      return "EulerAngles";
    case data_type::kBaroPressure:
      return "BaroPressure";
    case data_type::kDeltaV:
      return "DeltaV";
    case data_type::kAcceleration:
      return "Acceleration";
    case data_type::kFreeAcceleration:
      return "FreeAcceleration";
    case data_type::kAccelerationHr:
      return "AccelerationHR";
    case data_type::kAltitudeEllipsoid:
      return "AltitudeEllipsoid";
    case data_type::kPositionEcef:
      return "PositionEcef";
    case data_type::kLatLon:
      return "LatLon";
    case data_type::kGnssPvtData:
      return "GnssPvtData";
    case data_type::kGnssSatInfo:
      return "GnssSatInfo";
    case data_type::kRateOfTurn:
      return "RateOfTurn";
    case data_type::kDeltaQ:
      return "DeltaQ";
    case data_type::kRateOfTurnHr:
      return "RateOfTurnHR";
    case data_type::kMagneticField:
      return "MagneticField";
    case data_type::kVelocityXyz:
      return "VelocityXYZ";
    case data_type::kStatusByte:
      return "StatusByte";
    case data_type::kStatusWord:
      return "StatusWord";
    default:
      return "";
  }
}

std::string_view number_format_name(NumberFormat f) {
  switch (f) {
    case NumberFormat::kFloat32:
      return "float32";
    case NumberFormat::kFixed1220:
      return "fixed12.20";
    case NumberFormat::kFixed1632:
      return "fixed16.32";
    case NumberFormat::kFloat64:
      return "float64";
  }
  return "?";
}

std::string_view coordinate_frame_name(CoordinateFrame f) {
  switch (f) {
    case CoordinateFrame::kEnu:
      return "ENU";
    case CoordinateFrame::kNed:
      return "NED";
    case CoordinateFrame::kNwu:
      return "NWU";
    case CoordinateFrame::kReserved:
      return "reserved";
  }
  return "?";
}

}  // namespace armap::xsens
