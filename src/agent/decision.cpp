// Decision's notes, read as one line or by kind.
#include "prospec/agent/decision.h"

#include <algorithm>

namespace prospec::agent {

std::string Decision::note() const {
  std::string text;
  for (const auto& n : notes) text += (text.empty() ? "" : "; ") + n.text;
  return text;
}

bool Decision::has_note(NoteKind kind) const {
  return std::any_of(notes.begin(), notes.end(),
                     [kind](const DecisionNote& n) { return n.kind == kind; });
}

}  // namespace prospec::agent
