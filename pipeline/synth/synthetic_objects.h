// Built-in objects for synthetic captures, in their own frame: z up, standing on z = 0.
#pragma once

#include <string>
#include <vector>

#include "io/geometry/mesh.h"

namespace ulr {

// A bronze jug: a lathed body with a concave neck, a flared lip and a hollow mouth
// (concavities), and a handle that occludes the body from many views (Berrier et al.,
// Fig. 7). About 2 units tall.
TriangleMesh MakeJug();

// A weathered stone: a lumpy, grooved block with a hollow on top. Matte.
TriangleMesh MakeStone();

// A thin open shell, in the spirit of a bowl or a cape: a glossy metal bowl about 2
// units across with a wall 3-5% of its radius thick and a rim that rises and falls, so
// its inside shows through the opening, raised on a stand (MakeBowlStand) that is not
// part of the object.
TriangleMesh MakeBowl();
TriangleMesh MakeBowlStand();

// An open collar, a thin shell like a cape: a curved band about 2 units across from a
// hem of radius 1 up round a neck opening of radius 0.4, its wall 3.5% of the radius
// thick, its hem rising and falling; open at the neck and at the hem, so its inner wall
// shows through both; hovering on the bowl's stand, which is not part of the object.
TriangleMesh MakeCollar();

// "jug", "stone", "bowl" or "collar"; throws ulr::Error naming the choices for anything else.
TriangleMesh MakeSyntheticObject(const std::string& name);
// What the object stands on, outside its masks (empty: it stands on nothing drawn).
TriangleMesh MakeSyntheticSupport(const std::string& name);
std::vector<std::string> SyntheticObjectNames();

}  // namespace ulr
