#include "collada/collada_test_support.hpp"
TEST(Dbg, Print) {
  const char* f = std::getenv("DBG_FILE");
  if (!f) GTEST_SKIP();
  auto r = ossa::test::importFile(f);
  ASSERT_TRUE(r.ok()) << r.error().str();
  for (auto& c : r->clips) { std::cout << "clip " << c.name << "\n"; for (auto& t : c.tracks) std::cout << "  " << t.node << " " << t.name << " keys=" << t.rotation.times.size() << " first t=" << t.translation.values[0].x << "," << t.translation.values[0].y << "," << t.translation.values[0].z << "\n"; }
  for (std::size_t i = 0; i < r->skeleton.size(); ++i) std::cout << i << " " << r->skeleton.names[i] << " p=" << r->skeleton.parents[i] << " j=" << r->skeleton.is_joint[i] << "\n";
}
