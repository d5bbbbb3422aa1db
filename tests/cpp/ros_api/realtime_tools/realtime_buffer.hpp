// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): realtime_tools::RealtimeBuffer, used
// by the adapter compile test and by benchmarks/control_loop (whose timings depend on it
// following the real algorithm).
#ifndef ROS_API__REALTIME_TOOLS__REALTIME_BUFFER_HPP_
#define ROS_API__REALTIME_TOOLS__REALTIME_BUFFER_HPP_

#include <mutex>
#include <utility>

namespace realtime_tools
{
/// The algorithm of realtime_tools::RealtimeBuffer (Humble/Jazzy): two heap buffers swapped
/// under a try-lock in readFromRT(), a locked copy in writeFromNonRT().
template <class T>
class RealtimeBuffer
{
public:
  RealtimeBuffer() : non_rt_(new T()), rt_(new T()) {}
  ~RealtimeBuffer()
  {
    delete non_rt_;
    delete rt_;
  }
  RealtimeBuffer(const RealtimeBuffer &) = delete;
  RealtimeBuffer & operator=(const RealtimeBuffer &) = delete;

  void writeFromNonRT(const T & data)
  {
    std::lock_guard<std::mutex> guard(mutex_);
    *non_rt_ = data;
    new_data_ = true;
  }

  T * readFromRT()
  {
    std::unique_lock<std::mutex> guard(mutex_, std::try_to_lock);
    if (guard.owns_lock() && new_data_) {
      std::swap(non_rt_, rt_);
      new_data_ = false;
    }
    return rt_;
  }

private:
  std::mutex mutex_;
  T * non_rt_;
  T * rt_;
  bool new_data_ = false;
};
}  // namespace realtime_tools

#endif  // ROS_API__REALTIME_TOOLS__REALTIME_BUFFER_HPP_
