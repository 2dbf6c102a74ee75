#pragma once

// One trace's attribute, the arithmetic of docs/attributes.md: a kernel per thread, sharing the
// FFTW plans of the trace length.
#include <fftw3.h>

#include <array>
#include <vector>

#include "penumbra/attributes/Attributes.h"

namespace penumbra::attributes {

// FFTW_ESTIMATE plans (chosen without timing, so the same on every run and machine: FFTW_MEASURE
// may pick another algorithm per run, and with it other last bits) for a real trace of n samples:
// the forward real-to-complex transform and the backward complex transform of the analytic
// signal's spectrum, in place. Made and destroyed under one lock (FFTW's planner is not
// thread-safe); executing them on other aligned arrays is (fftw_execute_dft*).
class TracePlans {
  public:
    explicit TracePlans(int samples);
    ~TracePlans();
    TracePlans(const TracePlans&) = delete;
    TracePlans& operator=(const TracePlans&) = delete;
    int samples() const { return samples_; }
    fftw_plan forward() const { return forward_; }
    fftw_plan backward() const { return backward_; }

  private:
    int samples_;
    fftw_plan forward_ = nullptr, backward_ = nullptr;
};

// The 3 × 3 traces around one (null where the survey ends), row-major by inline then crossline
// offset (−1, 0, +1); centre() is index 4.
using TraceNeighbourhood = std::array<const float*, 9>;

class TraceKernel {
  public:
    TraceKernel(const TracePlans& plans, const AttributeParams& params);
    ~TraceKernel();
    TraceKernel(const TraceKernel&) = delete;
    TraceKernel& operator=(const TraceKernel&) = delete;
    // out[0 … samples) for the centre trace of `traces` (the other entries matter to semblance).
    void compute(const TraceNeighbourhood& traces, float* out);
    // The analytic signal of a trace (no data read as 0): real and imaginary parts, as
    // scipy.signal.hilbert gives them (double).
    void analyticSignal(const float* trace, double* real, double* imaginary);

  private:
    const TracePlans& plans_;
    AttributeParams params_;
    double* samples_;
    fftw_complex* spectrum_;
    std::vector<double> real_, imaginary_, energy_, coherent_;
};

}  // namespace penumbra::attributes
