// The two ways of publishing the state topics that the benchmark times around the same cycle,
// with the real ROS 2 Jazzy message structs (written at bench time by messages.py):
//
//  * RealtimePublisher<T>: realtime_tools' RealtimePublisher as it is (read in
//    include/realtime_tools/realtime_publisher.hpp): one thread per topic, started by the
//    constructor; update() try-locks the message mutex, fills msg_ and unlockAndPublish() sets
//    the turn to the non-real-time side, unlocks and notifies the condition variable; the thread
//    waits on it (Jazzy, realtime_tools >= 3: `updated_cond_.wait(lock, turn == NON_REALTIME)`),
//    copies msg_ into an outgoing message under the lock and publishes the copy. Humble's 2.x
//    polls instead (unless built with NON_POLLING): the thread unlocks, sleeps 500 us and locks
//    again until the turn changes, so update() finds the mutex held more often; `kPolling`
//    models that.
//  * Publisher<T>: what the generated adapter's one publisher thread calls (rclcpp's
//    Publisher::publish of a message it owns): modelled as the copy rclcpp's serialization makes
//    of it, counted.
#ifndef MULINEX_BENCH__PUBLISHERS_HPP_
#define MULINEX_BENCH__PUBLISHERS_HPP_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <thread>

#include "benchmark/benchmark.h"

namespace bench
{
/// rclcpp::Publisher<T> as the publisher thread sees it: publish() costs a copy of the message.
template <class T>
class Publisher
{
public:
  using SharedPtr = std::shared_ptr<Publisher>;
  void publish(const T & message)
  {
    T serialized = message;  // what rmw's serialization reads and writes
    benchmark::DoNotOptimize(serialized);
    count_.fetch_add(1, std::memory_order_relaxed);
  }
  std::size_t get_subscription_count() const { return 1; }
  std::size_t get_intra_process_subscription_count() const { return 0; }
  std::size_t count() const { return count_.load(std::memory_order_relaxed); }

private:
  std::atomic<std::size_t> count_{ 0 };
};

/// realtime_tools::RealtimePublisher<T> (Jazzy; Humble's polling loop with kPolling).
template <class T, bool kPolling = false>
class RealtimePublisher
{
public:
  T msg_;

  explicit RealtimePublisher(std::shared_ptr<Publisher<T>> publisher) : publisher_(std::move(publisher))
  {
    thread_ = std::thread([this]() { loop(); });
  }
  ~RealtimePublisher()
  {
    keep_running_ = false;
    updated_cond_.notify_one();
    thread_.join();
  }
  RealtimePublisher(const RealtimePublisher &) = delete;
  RealtimePublisher & operator=(const RealtimePublisher &) = delete;

  bool trylock()
  {
    if (msg_mutex_.try_lock()) {
      if (turn_ == State::kRealtime) {
        return true;
      }
      msg_mutex_.unlock();
    }
    return false;
  }
  void unlockAndPublish()
  {
    turn_ = State::kNonRealtime;
    msg_mutex_.unlock();
    updated_cond_.notify_one();
  }

private:
  enum class State : int { kRealtime, kNonRealtime, kNotStarted };

  void loop()
  {
    turn_ = State::kRealtime;
    while (keep_running_) {
      T outgoing;
      {
        std::unique_lock<std::mutex> lock(msg_mutex_);
        if constexpr (kPolling) {
          while (turn_ != State::kNonRealtime && keep_running_) {
            lock.unlock();
            std::this_thread::sleep_for(std::chrono::microseconds(500));
            lock.lock();
          }
        } else {
          updated_cond_.wait(lock, [this]() { return turn_ == State::kNonRealtime || !keep_running_; });
        }
        outgoing = msg_;
        turn_ = State::kRealtime;
      }
      if (keep_running_) {
        publisher_->publish(outgoing);
      }
    }
  }

  std::shared_ptr<Publisher<T>> publisher_;
  std::atomic<bool> keep_running_{ true };
  std::atomic<State> turn_{ State::kNotStarted };
  std::mutex msg_mutex_;
  std::condition_variable updated_cond_;
  std::thread thread_;
};
}  // namespace bench

#endif  // MULINEX_BENCH__PUBLISHERS_HPP_
