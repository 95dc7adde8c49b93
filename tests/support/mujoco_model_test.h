#pragma once
// A MuJoCo model loaded from memory as MuJoCo's documentation says (a heap mjVFS), with the
// test's own warning hook: MuJoCo's fixture style, where a warning is a failure. Shared by the
// MJCF export's tests (tests/sim/mjcf_export_test.cc, mjcf_arm_test.cc).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace finemotion::sim::testing {

inline std::vector<std::string>& MujocoWarnings() {
  static std::vector<std::string> warnings;
  return warnings;
}
inline void CatchMujocoWarning(const char* message) { MujocoWarnings().emplace_back(message); }

class MujocoModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    MujocoWarnings().clear();
    previous_ = mju_user_warning;
    mju_user_warning = CatchMujocoWarning;
  }
  void TearDown() override {
    mju_user_warning = previous_;
    Unload();
  }
  // Compiles `xml`; any error or compiler warning fails the test. Leaves m_ and d_ set, d_ after
  // one mj_forward.
  void Load(const std::string& xml) {
    Unload();
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    ASSERT_EQ(mj_makeEmptyFileVFS(vfs.get(), "t.xml", static_cast<int>(xml.size())), 0);
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "t.xml")], xml.data(), xml.size());
    char error[1000] = "";
    m_ = mj_loadXML("t.xml", vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
    ASSERT_NE(m_, nullptr) << error;
    EXPECT_STREQ(error, "");
    d_ = mj_makeData(m_);
    mj_forward(m_, d_);
    EXPECT_TRUE(MujocoWarnings().empty()) << MujocoWarnings().front();
  }
  void Unload() {
    if (d_ != nullptr) mj_deleteData(d_);
    if (m_ != nullptr) mj_deleteModel(m_);
    d_ = nullptr;
    m_ = nullptr;
  }
  // The first warning since SetUp, or empty.
  std::string FirstWarning() const {
    return MujocoWarnings().empty() ? std::string() : MujocoWarnings().front();
  }
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;

 private:
  void (*previous_)(const char*) = nullptr;
};

}  // namespace finemotion::sim::testing
