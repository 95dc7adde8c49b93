#pragma once
// Contact states (docs/contact.md): what the set of contacts at one pose amounts to.

#include <string_view>
#include <vector>

#include "contact/contact_point.h"

namespace finemotion::contact {

enum class ContactState {
  kNone,        // no contact within the margin
  kOnePoint,    // one contact point
  kTwoPoint,    // two separate contact points
  kThreePoint,  // three or more separate contact points
  kLine,        // a peg edge or side lying along a hole surface (2D: a side flush on a wall or
                // the bottom face flat on the bottom; 3D: a side line along a surface)
  kFace,        // 3D: a peg face flat on a hole surface (three or more points, one plane pair)
};
std::string_view ToString(ContactState state);

struct ContactStateInfo {
  ContactState state = ContactState::kNone;
  int points = 0;  // distinct contact points after merging coincident ones
};

// Classifies contacts as FindContacts returns them. Contacts closer than `merge_distance`
// (m) to each other count as one point. Two or more points with the same normal, lying in
// one plane across it, are a line (2D; 3D when collinear) or a face (3D, not collinear).
ContactStateInfo ClassifyContacts(const std::vector<ContactPoint>& contacts, int dimension,
                                  double merge_distance = 1e-9);

}  // namespace finemotion::contact
