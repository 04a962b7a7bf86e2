#pragma once
/// @file The tip's contact with the surface: bilateral (the papers' model, G q = 0 at all
/// times) or unilateral (it opens where the force would pull and closes where the gap
/// reaches 0), and the events of a unilateral contact (docs/theory.md, "Contact that opens").
#include <string>

namespace flexarm::dae {

/// A compliant surface: it pushes with k·p + c·ṗ (p the penetration) while that is > 0.
struct Surface {
  double stiffness = 0.0;  ///< k [N/m]; 0: a rigid surface
  double damping = 0.0;    ///< c [N s/m]
  [[nodiscard]] bool rigid() const { return !(stiffness > 0.0); }
};

/// A rebound slower than this closes the contact [m/s] (contact.capture_velocity's default):
/// what ends a bouncing sequence, whose impacts would otherwise come ever faster (Zeno).
inline constexpr double default_capture_velocity = 1e-3;

/// How the contact row of G behaves (contact.type, contact.restitution, …).
struct ContactLaw {
  bool unilateral = false;                             ///< false: bilateral
  double restitution = 0.0;                            ///< e ∈ [0, 1]: Newton's law at a rigid impact
  double capture_velocity = default_capture_velocity;  ///< [m/s]
  Surface surface;                                     ///< rigid unless its stiffness is > 0
};

/// Whether the tip is on the surface (its row of G holds, or the compliant surface pushes) or
/// away from it (λ = 0, the gap free).
enum class ContactMode { closed, open };

/// A contact force this far below 0 [N], or a gap this far below 0 [m], switches the mode:
/// the round-off a switch leaves (a released tip starts at gap ~1e-17 m) must not switch it
/// back at once.
inline constexpr double force_tolerance = 1e-9;
inline constexpr double gap_tolerance = 1e-12;

/// >= 0 while `mode` holds, < 0 once the contact should switch. Closed: the contact force (it
/// releases where it would pull). Open: the gap (it closes where the tip reaches the surface);
/// on a compliant surface that the tip still penetrates (a damped surface releases before
/// the penetration is 0), minus the push k p + c ṗ the surface would give (p = −gap, ṗ =
/// `approach_rate`).
[[nodiscard]] inline double switching_value(const ContactLaw& law, ContactMode mode, double gap, double approach_rate,
                                            double force)
{
  if (mode == ContactMode::closed) return force + force_tolerance;
  if (law.surface.rigid() || gap >= 0.0) return gap + gap_tolerance;
  return law.surface.stiffness * gap - law.surface.damping * approach_rate + force_tolerance;
}

/// What happened at a switch of a unilateral contact.
enum class ContactEventKind {
  impact,   ///< the tip hit a rigid surface: a velocity jump, rebounding at e times its speed
  capture,  ///< an impact whose rebound would have been slower than the capture velocity: it closed
  close,    ///< the contact closed without a jump (a compliant surface, or a touch at zero speed)
  release,  ///< the force reached zero and the contact opened
};

[[nodiscard]] inline const char* event_name(ContactEventKind k)
{
  switch (k) {
    case ContactEventKind::impact: return "impact";
    case ContactEventKind::capture: return "capture";
    case ContactEventKind::close: return "close";
    case ContactEventKind::release: return "release";
  }
  return "?";
}

/// One event of a run. Normal velocities are the tip's speed toward the surface, G v [m/s]
/// (> 0 approaching); the impulse is the surface's on the tip, ∫f dt over the jump [N s].
struct ContactEvent {
  double t = 0.0;  ///< [s]
  ContactEventKind kind = ContactEventKind::close;
  double velocity_before = 0.0;
  double velocity_after = 0.0;
  double impulse = 0.0;
  ContactMode mode_after = ContactMode::closed;
};

}  // namespace flexarm::dae
