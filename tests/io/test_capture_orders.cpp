// Per-order siblings (io/capture_orders.h): found by name beside the capture, in order, and
// refused, naming the file, when they are not the capture's parts (other bins, a stored order
// that is not the one in the name, a gap, a sum that is not the capture).
#include "ellipsis/io/capture_orders.h"

#include <gtest/gtest.h>

#include "ellipsis/core/error.h"
#include "ellipsis/io/scene_info.h"
#include "io_test_util.h"

namespace ellipsis {
namespace {

using CaptureOrdersTest = test::ScratchDir;

// Orders first..first+n-1 of `c` (each a differently weighted copy of its H) written as
// siblings of `path`, and c.H set to their sum rounded once, as the renderer does.
std::vector<Capture> write_orders(Capture& c, const std::filesystem::path& path, int first, int n) {
  std::vector<Capture> orders;
  std::vector<double> sum(c.H.size(), 0.0);
  for (int i = 0; i < n; ++i) {
    Capture o = c;
    for (std::size_t j = 0; j < o.H.size(); ++j) {
      o.H[j] = float(double(c.H[j]) / (1 + i) * (1 + double((j + std::size_t(i)) % 5) / 3));
      sum[j] += o.H[j];
    }
    o.scene_info = with_stored_order(c.scene_info, first + i);
    write_tal_capture(o, order_capture_path(path, first + i));
    orders.push_back(std::move(o));
  }
  for (std::size_t j = 0; j < c.H.size(); ++j) c.H[j] = float(sum[j]);
  write_tal_capture(c, path);
  c = read_capture(path);
  return orders;
}

std::string refusal(const Capture& c, const std::filesystem::path& path) {
  try {
    read_sibling_orders(c, path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(CaptureOrdersTest, NamesAndFindsSiblings) {
  EXPECT_EQ(order_capture_path("out/a.h5", 4), std::filesystem::path("out/a.order4.h5"));
  Capture c = test::make_capture(3, 2, 6);
  const auto path = dir() / "cap.h5";
  write_tal_capture(c, path);
  test::write_text(dir() / "cap.orderx.h5", "not a sibling");    // ignored: no order number
  test::write_text(dir() / "other.order3.h5", "not a sibling");  // another capture's
  EXPECT_TRUE(read_sibling_orders(read_capture(path), path).orders.empty());

  const std::vector<Capture> o = write_orders(c, path, 3, 3);
  const SiblingOrders s = read_sibling_orders(c, path);
  ASSERT_EQ(s.orders.first, 3);
  ASSERT_EQ(s.orders.H.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.orders.H[std::size_t(i)], o[std::size_t(i)].H) << i;
    EXPECT_EQ(s.files[std::size_t(i)], order_capture_path(path, 3 + i));
  }
}

TEST_F(CaptureOrdersTest, RefusesSiblingsThatAreNotTheCapturesParts) {
  Capture c = test::make_capture(3, 2, 6);
  const auto path = dir() / "cap.h5";
  std::vector<Capture> o = write_orders(c, path, 3, 3);
  const auto o4 = order_capture_path(path, 4);

  // Other bins.
  Capture wrong = test::make_capture(3, 2, 7);
  wrong.scene_info = with_stored_order(wrong.scene_info, 4);
  write_tal_capture(wrong, o4);
  std::string e = refusal(c, path);
  EXPECT_NE(e.find(o4.string()), std::string::npos) << e;
  EXPECT_NE(e.find("7 bins"), std::string::npos) << e;

  // The stored order is not the name's.
  Capture o3 = o[0];
  write_tal_capture(o3, o4);
  e = refusal(c, path);
  EXPECT_NE(e.find(o4.string()), std::string::npos) << e;
  EXPECT_NE(e.find("says order 3"), std::string::npos) << e;

  // Right header and order, values from elsewhere: the sum is not the capture.
  Capture other = o[1];
  other.H[5] *= 1.001f;
  write_tal_capture(other, o4);
  e = refusal(c, path);
  EXPECT_NE(e.find(path.string()), std::string::npos) << e;
  EXPECT_NE(e.find("do not sum"), std::string::npos) << e;
  EXPECT_NE(e.find("pair 0 bin 5"), std::string::npos) << e;

  // A gap: order 4 missing between 3 and 5.
  std::filesystem::remove(o4);
  e = refusal(c, path);
  EXPECT_NE(e.find(o4.string()), std::string::npos) << e;
  EXPECT_NE(e.find("absent"), std::string::npos) << e;

  // Restored, the siblings are accepted again.
  write_tal_capture(o[1], o4);
  EXPECT_EQ(refusal(c, path), "");
}

}  // namespace
}  // namespace ellipsis
