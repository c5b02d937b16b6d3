#pragma once
// The v2vlp QoS profiles (qos/v2vlp_profiles.xml): where the file is found and the profile
// names the participants look their DataWriter/DataReader QoS up by.

#include <optional>
#include <string>

namespace v2vlp::participants {

namespace profile {
inline constexpr const char* participant = "v2vlp_participant";
inline constexpr const char* participant_discovery_client = "v2vlp_participant_discovery_client";
// The default participant with the DDS-Security plugins switched on; each participant's files
// come from SecurityFiles (participant.hpp, security.hpp) or from a copy of the profile.
inline constexpr const char* participant_secure = "v2vlp_participant_secure";
inline constexpr const char* beacon_writer = "v2vlp_beacon_writer";
inline constexpr const char* beacon_reader = "v2vlp_beacon_reader";
inline constexpr const char* photodiode_writer = "v2vlp_photodiode_writer";
inline constexpr const char* photodiode_reader = "v2vlp_photodiode_reader";
inline constexpr const char* relative_pose_writer = "v2vlp_relative_pose_writer";
inline constexpr const char* relative_pose_reader = "v2vlp_relative_pose_reader";
inline constexpr const char* ground_truth_writer = "v2vlp_ground_truth_writer";
inline constexpr const char* ground_truth_reader = "v2vlp_ground_truth_reader";
inline constexpr const char* station_info_writer = "v2vlp_station_info_writer";
inline constexpr const char* station_info_reader = "v2vlp_station_info_reader";
inline constexpr const char* absolute_pose_writer = "v2vlp_absolute_pose_writer";
inline constexpr const char* absolute_pose_reader = "v2vlp_absolute_pose_reader";
}  // namespace profile

inline constexpr const char* kProfilesFileName = "v2vlp_profiles.xml";
inline constexpr const char* kProfilesEnvironmentVariable = "FASTRTPS_DEFAULT_PROFILES_FILE";

// The shipped profiles file next to the running executable: <exe>/../qos/ (build tree) or
// <exe>/../share/v2vlp/qos/ (installed). nullopt when neither exists.
std::optional<std::string> find_installed_profiles_file();

// Loads the profiles the v2vlp commands use, in this order of precedence:
//  1. explicit_file (the commands' --profiles option), which then replaces the environment's;
//  2. the file named by FASTRTPS_DEFAULT_PROFILES_FILE (Fast DDS loads it itself);
//  3. find_installed_profiles_file().
// Returns the file in effect. Throws std::runtime_error naming the file when loading fails or
// when no file can be found.
std::string load_profiles(const std::optional<std::string>& explicit_file = std::nullopt);

}  // namespace v2vlp::participants
