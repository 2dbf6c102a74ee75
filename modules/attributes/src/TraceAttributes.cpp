#include "TraceAttributes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>

namespace penumbra::attributes {
namespace {

std::mutex& plannerMutex() {
    static std::mutex mutex;
    return mutex;
}

bool finite(float v) {
    return std::isfinite(v);
}

}  // namespace

TracePlans::TracePlans(int samples) : samples_(samples) {
    std::lock_guard lock(plannerMutex());
    double* in = fftw_alloc_real(static_cast<std::size_t>(samples));
    fftw_complex* spectrum = fftw_alloc_complex(static_cast<std::size_t>(samples));
    forward_ = fftw_plan_dft_r2c_1d(samples, in, spectrum, FFTW_ESTIMATE);
    backward_ = fftw_plan_dft_1d(samples, spectrum, spectrum, FFTW_BACKWARD, FFTW_ESTIMATE);
    fftw_free(in);
    fftw_free(spectrum);
}

TracePlans::~TracePlans() {
    std::lock_guard lock(plannerMutex());
    if (forward_) fftw_destroy_plan(forward_);
    if (backward_) fftw_destroy_plan(backward_);
}

TraceKernel::TraceKernel(const TracePlans& plans, const AttributeParams& params)
    : plans_(plans),
      params_(params),
      samples_(fftw_alloc_real(static_cast<std::size_t>(plans.samples()))),
      spectrum_(fftw_alloc_complex(static_cast<std::size_t>(plans.samples()))),
      real_(static_cast<std::size_t>(plans.samples())),
      imaginary_(real_.size()),
      energy_(real_.size()),
      coherent_(real_.size()) {}

TraceKernel::~TraceKernel() {
    fftw_free(samples_);
    fftw_free(spectrum_);
}

void TraceKernel::analyticSignal(const float* trace, double* real, double* imaginary) {
    const int n = plans_.samples();
    for (int i = 0; i < n; ++i) samples_[i] = finite(trace[i]) ? trace[i] : 0.0;
    // X = FFT(x) (bins 0 … n/2), then X·h with h = 1 at 0 (and at n/2 for even n), 2 between,
    // 0 above: scipy.signal.hilbert's weights. Inverse, divided by n.
    fftw_execute_dft_r2c(plans_.forward(), samples_, spectrum_);
    const int half = n / 2;
    const int doubledEnd = n % 2 == 0 ? half : half + 1;  // bins [1, doubledEnd) are doubled
    for (int k = 1; k < doubledEnd; ++k) spectrum_[k][0] *= 2.0, spectrum_[k][1] *= 2.0;
    for (int k = half + 1; k < n; ++k) spectrum_[k][0] = spectrum_[k][1] = 0.0;
    fftw_execute_dft(plans_.backward(), spectrum_, spectrum_);
    const double scale = 1.0 / n;
    for (int i = 0; i < n; ++i) {
        real[i] = spectrum_[i][0] * scale;
        imaginary[i] = spectrum_[i][1] * scale;
    }
}

void TraceKernel::compute(const TraceNeighbourhood& traces, float* out) {
    const int n = plans_.samples();
    const float* centre = traces[4];
    const int window = params_.window;
    constexpr double kRadiansToDegrees = 180.0 / std::numbers::pi;
    switch (params_.kind) {
        case AttributeKind::Envelope:
        case AttributeKind::Phase:
        case AttributeKind::CosinePhase:
        case AttributeKind::Frequency: {
            analyticSignal(centre, real_.data(), imaginary_.data());
            const double* re = real_.data();
            const double* im = imaginary_.data();
            for (int i = 0; i < n; ++i) {
                double value = 0.0;
                const double envelope = std::sqrt(re[i] * re[i] + im[i] * im[i]);
                switch (params_.kind) {
                    case AttributeKind::Envelope:
                        value = envelope;
                        break;
                    case AttributeKind::Phase:
                        value = std::atan2(im[i], re[i]) * kRadiansToDegrees;
                        break;
                    case AttributeKind::CosinePhase:
                        value = envelope > 0.0 ? re[i] / envelope : 0.0;
                        break;
                    default: {
                        // The phase advance from sample a to sample b, arg(z_b · conj(z_a)), over
                        // their distance: central inside the trace, one-sided at its ends.
                        const int a = i > 0 ? i - 1 : i, b = i + 1 < n ? i + 1 : i;
                        if (a == b) break;  // a trace of one sample
                        const double cross = im[b] * re[a] - re[b] * im[a];
                        const double dot = re[b] * re[a] + im[b] * im[a];
                        value = std::atan2(cross, dot) /
                                (2.0 * std::numbers::pi * double(b - a) * params_.sampleInterval);
                    }
                }
                out[i] = static_cast<float>(value);
            }
            break;
        }
        case AttributeKind::Rms:
            for (int i = 0; i < n; ++i) {
                double sum = 0.0;
                int count = 0;
                for (int k = std::max(0, i - window); k <= std::min(n - 1, i + window); ++k)
                    if (finite(centre[k])) sum += double(centre[k]) * centre[k], ++count;
                // (count is 0 only where sample i itself is no data, which is NaN below anyway.)
                out[i] = static_cast<float>(std::sqrt(sum / count));
            }
            break;
        case AttributeKind::Semblance: {
            int traceCount = 0;
            for (const float* t : traces) traceCount += t != nullptr;
            // Per sample: the stack's energy and the traces' energy, summed over the window below.
            for (int k = 0; k < n; ++k) {
                double stack = 0.0, energy = 0.0;
                for (const float* t : traces) {
                    if (!t) continue;
                    const double u = finite(t[k]) ? t[k] : 0.0;
                    stack += u;
                    energy += u * u;
                }
                coherent_[static_cast<std::size_t>(k)] = stack * stack;
                energy_[static_cast<std::size_t>(k)] = energy;
            }
            for (int i = 0; i < n; ++i) {
                double numerator = 0.0, denominator = 0.0;
                for (int k = std::max(0, i - window); k <= std::min(n - 1, i + window); ++k) {
                    numerator += coherent_[static_cast<std::size_t>(k)];
                    denominator += energy_[static_cast<std::size_t>(k)];
                }
                denominator *= traceCount;
                // A window without energy has no discontinuity to show (docs/attributes.md).
                out[i] = denominator > 0.0 ? static_cast<float>(numerator / denominator) : 1.0f;
            }
            break;
        }
    }
    // No data in, no data out.
    for (int i = 0; i < n; ++i)
        if (!finite(centre[i])) out[i] = std::numeric_limits<float>::quiet_NaN();
}

}  // namespace penumbra::attributes
