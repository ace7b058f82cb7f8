#pragma once
// Long C++ calls from Python that Ctrl-C can stop: the work runs on a worker thread while the
// calling (Python) thread waits with the GIL released and checks for signals every 50 ms. On a
// signal it asks the work to stop (stop()), waits for it to end and raises the Python exception
// (KeyboardInterrupt for SIGINT); the work's own exceptions arrive as usual.
#include <pybind11/pybind11.h>

#include <chrono>
#include <future>
#include <utility>

namespace mesocontact::bindings {

template <class Work, class Stop>
auto interruptible(Work&& work, Stop&& stop) {
  namespace py = pybind11;
  auto done = std::async(std::launch::async, std::forward<Work>(work));
  for (;;) {
    {
      py::gil_scoped_release release;
      if (done.wait_for(std::chrono::milliseconds(50)) == std::future_status::ready) break;
    }
    if (PyErr_CheckSignals() != 0) {
      stop();
      {
        py::gil_scoped_release release;
        done.wait();
      }
      try {
        done.get();
      } catch (...) {  // the work's answer to stop(): the signal's exception is the one to raise
      }
      throw py::error_already_set();
    }
  }
  return done.get();
}

}  // namespace mesocontact::bindings
