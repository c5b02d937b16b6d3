// DDS-Security (Fast DDS's builtin PKI-DH, Access-Permissions, AES-GCM-GMAC) between real
// participants in one process, one domain per test. The certificates and signed documents are
// made at test time by scripts/make_security.sh, into a temporary directory.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "rotation_scenario.hpp"
#include "test_domain.hpp"
#include "v2vlp/participants/localization_service.hpp"
#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/publishers.hpp"
#include "v2vlp/participants/security.hpp"
#include "v2vlp/participants/subscribers.hpp"

namespace security_test {  // the file's own names: test files share unity batches
namespace {

using namespace v2vlp;
using namespace v2vlp::participants;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test::wait_until;

constexpr int kBinaryOffset = 0;  // the same range as service_test.cpp: one index per test of this binary
// Authentication (a handshake per pair of participants) and discovery take about a second here,
// but once more than 10 s under the sanitizers beside a multi-process test on two cores; 20 s
// only bounds a failure.
constexpr auto kMatchTimeout = 20s;
// How long an intruder publishes while nothing may arrive from it; a valid writer's first
// samples arrive well within it (checked in the same test).
constexpr auto kIntruderWindow = 2500ms;
constexpr double kPoseTolerance = 1e-6;  // noiseless readings, exact headings (as service_test.cpp)

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs scripts/make_security.sh with `args`; its exit status, its output in `log`.
int make_security(const std::string& args, std::string& log) {
  const fs::path out = fs::temp_directory_path() / ("v2vlp-make-security-" + std::to_string(::getpid()) + ".log");
  const std::string command = std::string("bash '") + V2VLP_TEST_MAKE_SECURITY + "' " + args + " >'" +
                              out.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  log = read_file(out);
  fs::remove(out);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { load_profiles(std::string(V2VLP_TEST_PROFILES)); }

  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("v2vlp-security-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // The deployment: two vehicles that publish and subscribe, one that may only subscribe.
    std::string log;
    ASSERT_EQ(make_security("'" + pki().string() + "' --vehicles 2 --subscribe-only watcher", log), 0) << log;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  int domain() const { return test::test_domain_id(kBinaryOffset); }
  fs::path pki() const { return dir_ / "pki"; }
  SecurityFiles files(const std::string& name) const { return SecurityFiles::from_directory(pki().string(), name); }
  std::unique_ptr<OwnedParticipant> secured(const std::string& name) const {
    return std::make_unique<OwnedParticipant>(domain(), profile::participant_secure, files(name));
  }

  // The intruder's beacons (station 7) and its photodiode samples for vehicle 1 (from station 7)
  // must not reach vehicle 1's secured localizer, nor its poses the intruder, while vehicle 2's
  // (valid certificate, same domain, same time) do.
  void expect_delivers_nothing(OwnedParticipant& intruder) {
    const auto localizer_side = secured("vehicle1");
    LocalizationService service(localizer_side->get(), test::front_sensor_vehicle(1), {});
    std::mutex mutex;
    std::set<std::uint32_t> beacon_stations, sample_stations;
    BeaconSubscription beacons_seen(localizer_side->get(), [&](const msg::Beacon& b) {
      std::lock_guard<std::mutex> l(mutex);
      beacon_stations.insert(b.station_id());
    });
    PhotodiodeSubscription samples_seen(localizer_side->get(), [&](const msg::PhotodiodeSample& s) {
      std::lock_guard<std::mutex> l(mutex);
      sample_stations.insert(s.tx_station_id());
    });

    BeaconPublisher intruder_beacons(intruder.get());
    PhotodiodePublisher intruder_samples(intruder.get());
    RelativePoseSubscription intruder_poses(intruder.get(), [](const msg::RelativePose&) {});

    const auto valid_side = secured("vehicle2");
    BeaconPublisher valid_beacons(valid_side->get());
    PhotodiodePublisher valid_samples(valid_side->get());
    // Discovery and authentication done: the valid writers are matched.
    ASSERT_TRUE(wait_until([&] { return valid_beacons.matched_readers() == 2 && valid_samples.matched_readers() == 2 &&
                                        service.matched_beacon_writers() >= 1 &&
                                        service.matched_photodiode_writers() >= 1; },
                           kMatchTimeout))
        << "valid writers matched " << valid_beacons.matched_readers() << ", " << valid_samples.matched_readers();

    const auto intruder_vehicle = test::front_sensor_vehicle(7);
    int k = 0;
    auto publish = [&](BeaconPublisher& beacons, PhotodiodePublisher& samples, const VehicleConfig& v) {
      const double t = 0.02 * k;
      beacons.publish(make_beacon(v, t, 0.0, Eigen::Vector2d::Zero(), k ? 0.0 : -1.0));
      samples.publish({1, 0, v.station_id, 0, t, 1e-6});
    };
    // The intruder alone, then both: the valid vehicle's data must get through in the same time.
    const auto alone_until = std::chrono::steady_clock::now() + kIntruderWindow;
    while (std::chrono::steady_clock::now() < alone_until) {
      publish(intruder_beacons, intruder_samples, intruder_vehicle);
      ++k;
      std::this_thread::sleep_for(20ms);
    }
    const ServiceStats alone = service.stats();
    EXPECT_EQ(alone.input.beacons_received, 0u);
    EXPECT_EQ(alone.input.samples_received, 0u);

    const auto valid_vehicle = test::front_sensor_vehicle(2);
    const auto both_until = std::chrono::steady_clock::now() + kIntruderWindow;
    bool through = false;
    while (std::chrono::steady_clock::now() < both_until) {
      publish(intruder_beacons, intruder_samples, intruder_vehicle);
      publish(valid_beacons, valid_samples, valid_vehicle);
      ++k;
      std::this_thread::sleep_for(20ms);
      const ServiceStats st = service.stats();
      through = st.input.beacons_received > 0 && st.input.samples_received > 0;
      std::lock_guard<std::mutex> l(mutex);
      through = through && beacon_stations.count(2) && sample_stations.count(2);
    }
    EXPECT_TRUE(through) << "the valid vehicle's samples did not arrive within the window either";

    std::lock_guard<std::mutex> l(mutex);
    EXPECT_EQ(beacon_stations.count(7), 0u) << "an intruder's beacon was delivered";
    EXPECT_EQ(sample_stations.count(7), 0u) << "an intruder's photodiode sample was delivered";
    EXPECT_EQ(intruder_beacons.matched_readers(), 0);
    EXPECT_EQ(intruder_samples.matched_readers(), 0);
    EXPECT_EQ(intruder_poses.matched_writers(), 0);
    EXPECT_EQ(intruder_poses.received(), 0u);
    EXPECT_EQ(service.matched_beacon_writers(), 1) << "only the valid vehicle's writer";
    EXPECT_EQ(service.matched_photodiode_writers(), 1);
  }

  fs::path dir_;
};

TEST_F(SecurityTest, SecuredVehiclesWithValidCertificatesExchangeBeaconsSamplesAndPoses) {
  const auto vehicle_side = secured("vehicle2");
  const auto service_side = secured("vehicle1");
  BeaconPublisher beacons(vehicle_side->get());
  PhotodiodePublisher samples(vehicle_side->get());
  std::mutex mutex;
  std::vector<msg::RelativePose> received;
  RelativePoseSubscription poses(vehicle_side->get(), [&](const msg::RelativePose& p) {
    std::lock_guard<std::mutex> lock(mutex);
    received.push_back(p);
  });
  test::Scenario s = test::facing_pair();
  s.duration_s = 3.0;  // vehicle 1 turns over [0.5, 2.5] s
  LocalizationService service(service_side->get(), s.vehicles[0].config, {});
  ASSERT_TRUE(wait_until([&] { return beacons.matched_readers() >= 1 && samples.matched_readers() >= 1 &&
                                      service.matched_beacon_writers() >= 1 &&
                                      service.matched_photodiode_writers() >= 1 && poses.matched_writers() >= 1; },
                         kMatchTimeout));
  const auto bs = s.beacons();
  std::size_t b = 0;
  for (const auto& x : s.samples()) {
    while (b < bs.size() && bs[b].time_s <= x.time_s) beacons.publish(bs[b++]);
    samples.publish(x);
    std::this_thread::sleep_for(1ms);  // paced, for the best-effort readers' history
  }
  ASSERT_TRUE(wait_until([&] { return service.stats().poses_published > 20; }, kMatchTimeout))
      << "poses " << service.stats().poses_published << ", beacons " << service.stats().input.beacons_received
      << ", samples " << service.stats().input.samples_received;
  const std::uint64_t published = service.stats().poses_published;
  ASSERT_TRUE(wait_until([&] { std::lock_guard<std::mutex> l(mutex); return received.size() >= std::min<std::uint64_t>(published, 20); },
                         kMatchTimeout));
  std::lock_guard<std::mutex> lock(mutex);
  int ok = 0;
  for (const auto& p : received) {
    EXPECT_EQ(p.ego_station_id(), 1u);
    EXPECT_EQ(p.neighbour_station_id(), 2u);
    if (p.status() != "ok" || p.method() == "window" || p.method() == "snapshot") continue;
    ++ok;  // a two-sample pose: exact on noiseless readings (decrypted intact)
    const auto truth = s.truth(1, 2, p.time_s());
    EXPECT_NEAR((Eigen::Vector2d(p.x_forward_m(), p.y_left_m()) - truth.position_body).norm(), 0.0, kPoseTolerance);
  }
  EXPECT_GT(ok, 0);
}

TEST_F(SecurityTest, AParticipantWithoutACertificateDeliversNothingToASecuredLocalizer) {
  OwnedParticipant plain(domain());  // the default profile: no security plugins
  expect_delivers_nothing(plain);
}

TEST_F(SecurityTest, AParticipantCertifiedByAnotherCaDeliversNothingToASecuredLocalizer) {
  // A complete PKI of its own (CA, certificate, governance, permissions): everything checks out
  // locally, but its certificate was not signed by the CA the vehicles trust.
  std::string log;
  const fs::path rogue = dir_ / "rogue";
  ASSERT_EQ(make_security("'" + rogue.string() + "' vehicle2", log), 0) << log;
  OwnedParticipant intruder(domain(), profile::participant_secure,
                            SecurityFiles::from_directory(rogue.string(), "vehicle2"));
  expect_delivers_nothing(intruder);
}

TEST_F(SecurityTest, ASubscribeOnlyVehicleCannotPublishButStillReceives) {
  const auto watcher = secured("watcher");
  for (const auto& attempt : {"beacon", "photodiode", "relative_pose"}) {
    try {
      if (std::string(attempt) == "beacon") {
        BeaconPublisher denied(watcher->get());
      } else if (std::string(attempt) == "photodiode") {
        PhotodiodePublisher denied(watcher->get());
      } else {
        LocalizationService denied(watcher->get(), test::front_sensor_vehicle(3), {});  // publishes poses
      }
      ADD_FAILURE() << "a subscribe-only participant created a v2vlp/" << attempt << " writer";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("create data writer v2vlp/") + attempt), std::string::npos)
          << e.what();
    }
  }
  std::atomic<int> from_vehicle2{0};
  BeaconSubscription subscription(watcher->get(), [&](const msg::Beacon& b) {
    if (b.station_id() == 2) ++from_vehicle2;
  });
  const auto vehicle = secured("vehicle2");
  BeaconPublisher beacons(vehicle->get());
  ASSERT_TRUE(wait_until([&] { return beacons.matched_readers() == 1 && subscription.matched_writers() == 1; },
                         kMatchTimeout));
  const auto v = test::front_sensor_vehicle(2);
  int k = 0;
  EXPECT_TRUE(wait_until([&] {
    beacons.publish(make_beacon(v, 0.1 * k++, 0.0, Eigen::Vector2d::Zero(), -1.0));
    std::this_thread::sleep_for(20ms);
    return from_vehicle2 > 0;
  }, kMatchTimeout));
}

TEST_F(SecurityTest, AMissingSecurityFileIsNamedBeforeAnythingIsCreated) {
  SecurityFiles f = files("vehicle1");
  f.private_key = (pki() / "vehicle1" / "no_such_key.pem").string();
  try {
    OwnedParticipant p(domain(), profile::participant_secure, f);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("private key " + f.private_key), std::string::npos) << e.what();
  }
  try {
    OwnedParticipant p(domain(), profile::participant_secure, files("nobody"));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((pki() / "nobody" / "cert.pem").string()), std::string::npos) << e.what();
  }
  // The secure profile without files: refused with a hint, not a bare Fast DDS failure.
  try {
    OwnedParticipant p(domain(), profile::participant_secure);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("switches DDS-Security on"), std::string::npos) << e.what();
  }
}

TEST_F(SecurityTest, PermissionsSignedForAnotherVehicleAreRefusedAtCreation) {
  SecurityFiles f = files("vehicle1");
  f.permissions = files("vehicle2").permissions;  // the grant's subject is CN=vehicle2
  try {
    OwnedParticipant p(domain(), profile::participant_secure, f);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Fast DDS refused the security files"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(f.permissions), std::string::npos) << e.what();
  }
}

TEST_F(SecurityTest, TheScriptKeepsItsCaAndCertificatesWhenRunAgain) {
  const std::string ca = read_file(pki() / "ca_cert.pem"), cert = read_file(pki() / "vehicle1" / "cert.pem");
  std::string log;
  ASSERT_EQ(make_security("'" + pki().string() + "' --vehicles 3", log), 0) << log;
  EXPECT_EQ(read_file(pki() / "ca_cert.pem"), ca);
  EXPECT_EQ(read_file(pki() / "vehicle1" / "cert.pem"), cert);
  EXPECT_TRUE(fs::is_regular_file(pki() / "vehicle3" / "permissions.smime"));
  const std::string grant = read_file(pki() / "watcher" / "permissions.xml");
  EXPECT_EQ(grant.find("<publish>"), std::string::npos) << grant;
  EXPECT_NE(grant.find("<subscribe>"), std::string::npos) << grant;
  // The new vehicle is usable: a participant with its files is created.
  EXPECT_NO_THROW({ OwnedParticipant p(domain(), profile::participant_secure, files("vehicle3")); });

  EXPECT_EQ(make_security("--help", log), 0);
  EXPECT_NE(log.find("--subscribe-only"), std::string::npos);
  EXPECT_EQ(make_security("", log), 2);
  EXPECT_NE(log.find("no OUT_DIR"), std::string::npos) << log;
  EXPECT_EQ(make_security("'" + pki().string() + "' 'two words'", log), 2);
  EXPECT_NE(log.find("participant name 'two words'"), std::string::npos) << log;
  // A certificate its CA did not sign is an error, not silently kept.
  fs::copy_file(dir_ / "pki" / "vehicle1" / "cert.pem", dir_ / "cert.pem");
  std::string rogue_log;
  ASSERT_EQ(make_security("'" + (dir_ / "other").string() + "' vehicle1", rogue_log), 0) << rogue_log;
  fs::copy_file(dir_ / "cert.pem", dir_ / "other" / "vehicle1" / "cert.pem", fs::copy_options::overwrite_existing);
  EXPECT_EQ(make_security("'" + (dir_ / "other").string() + "' vehicle1", log), 2);
  EXPECT_NE(log.find("was not signed by"), std::string::npos) << log;
}

}  // namespace
}  // namespace security_test
