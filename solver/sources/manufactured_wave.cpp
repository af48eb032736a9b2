#include "sources/manufactured_wave.hpp"

#include <cmath>

namespace inchm {
namespace {

/// sigma(b) = sin(b) / b and its derivative. Near the axis (small b) the direct formulas lose
/// digits to cancellation (b cos b - sin b ~ -b^3/3), so a short series is used there; at the
/// switch b = 0.05 the dropped series term is below 1e-18 relative.
void sinc_and_derivative(double b, double& sigma, double& dsigma) {
  if (std::abs(b) < 0.05) {
    const double b2 = b * b;
    sigma = 1.0 - b2 / 6.0 * (1.0 - b2 / 20.0 * (1.0 - b2 / 42.0 * (1.0 - b2 / 72.0)));
    dsigma = -b / 3.0 * (1.0 - b2 / 10.0 * (1.0 - b2 / 28.0 * (1.0 - b2 / 54.0)));
    return;
  }
  sigma = std::sin(b) / b;
  dsigma = (b * std::cos(b) - std::sin(b)) / (b * b);
}

}  // namespace

ManufacturedWave::ManufacturedWave(const ManufacturedWaveParameters& p, GeometryKind geometry)
    : p_(p),
      axisymmetric_(geometry == GeometryKind::Axisymmetric),
      entropy_(p.pressure / std::pow(p.density, p.gamma)) {}

ManufacturedState ManufacturedWave::state(double X, double Y, double t) const {
  const double k = p_.wavenumber, wt = p_.angular_frequency * t;
  const double s = p_.amplitude * (1.0 - std::cos(wt));
  const double ds = p_.amplitude * p_.angular_frequency * std::sin(wt);
  const double sa = std::sin(k * X), ca = std::cos(k * X), sb = std::sin(k * Y), cb = std::cos(k * Y);
  ManufacturedState out;
  out.x = X + s * sa * cb;
  out.y = Y + s * ca * sb;
  out.u = ds * sa * cb;
  out.w = ds * ca * sb;
  const double diag = 1.0 + s * k * ca * cb, off = s * k * sa * sb;
  double jac = diag * diag - off * off;
  if (axisymmetric_) {
    double sigma = 1, dsigma = 0;
    sinc_and_derivative(k * Y, sigma, dsigma);
    jac *= 1.0 + s * k * ca * sigma;  // y / Y, written without the 0/0 at the axis
  }
  out.jacobian = jac;
  out.density = p_.density / jac;
  out.pressure = entropy_ * std::pow(out.density, p_.gamma);
  out.energy = out.pressure / ((p_.gamma - 1.0) * out.density);
  return out;
}

ManufacturedLabelTerms ManufacturedWave::label_terms(double X, double Y) const {
  const double k = p_.wavenumber;
  ManufacturedLabelTerms q;
  q.sa = std::sin(k * X), q.ca = std::cos(k * X), q.sb = std::sin(k * Y), q.cb = std::cos(k * Y);
  if (axisymmetric_) sinc_and_derivative(k * Y, q.sigma, q.dsigma);
  return q;
}

void ManufacturedWave::acceleration(double X, double Y, double t, double& gx, double& gy) const {
  acceleration(label_terms(X, Y), t, gx, gy);
}

void ManufacturedWave::acceleration(const ManufacturedLabelTerms& q, double t, double& gx, double& gy) const {
  const double k = p_.wavenumber, wt = p_.angular_frequency * t;
  const double s = p_.amplitude * (1.0 - std::cos(wt));
  const double dds = p_.amplitude * p_.angular_frequency * p_.angular_frequency * std::cos(wt);
  const double sa = q.sa, ca = q.ca, sb = q.sb, cb = q.cb;

  // F = I + s grad phi = [[d, -o], [-o, d]] with d = 1 + s k C, o = s k S (C = ca cb, S = sa sb).
  const double C = ca * cb, S = sa * sb;
  const double d = 1.0 + s * k * C, o = s * k * S;
  const double det = d * d - o * o;
  // grad_X C = -k (sa cb, ca sb), grad_X S = k (ca sb, sa cb).
  const double dCx = -k * sa * cb, dCy = -k * ca * sb, dSx = k * ca * sb, dSy = k * sa * cb;
  // grad_X ln det F.
  double lx = 2.0 * s * k * (d * dCx - o * dSx) / det;
  double ly = 2.0 * s * k * (d * dCy - o * dSy) / det;
  double jac = det;
  if (axisymmetric_) {
    // J = det F * q, q = y / Y = 1 + s k ca sigma(kY): add grad_X ln q.
    const double ratio = 1.0 + s * k * ca * q.sigma;
    lx += -s * k * k * sa * q.sigma / ratio;
    ly += s * k * k * ca * q.dsigma / ratio;
    jac *= ratio;
  }
  const double rho = p_.density / jac;
  const double c2 = p_.gamma * entropy_ * std::pow(rho, p_.gamma - 1.0);
  // F^{-T} = F^{-1} = [[d, o], [o, d]] / det.
  const double fx = (d * lx + o * ly) / det, fy = (o * lx + d * ly) / det;
  gx = dds * sa * cb - c2 * fx;
  gy = dds * ca * sb - c2 * fy;
}

}  // namespace inchm
