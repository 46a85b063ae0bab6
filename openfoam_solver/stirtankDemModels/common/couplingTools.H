/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Description
    Two small facts the coupling uses in several places: a sphere's volume,
    and the patch types of particle-derived fields (zero gradient, so
    smoothing keeps the volume integral, except where the mesh imposes a
    constraint: cyclic, processor, empty, symmetry...).

\*---------------------------------------------------------------------------*/

#ifndef couplingTools_H
#define couplingTools_H

#include "fvMesh.H"
#include "mathematicalConstants.H"

namespace Foam
{

inline scalar sphereVolume(const scalar radius)
{
    return 4.0/3.0*constant::mathematical::pi*pow3(radius);
}

inline wordList exchangeTypes(const fvMesh& mesh)
{
    wordList types(mesh.boundary().size(), "zeroGradient");
    forAll(mesh.boundary(), patchi)
    {
        const word& t = mesh.boundary()[patchi].type();
        if (polyPatch::constraintType(t))
        {
            types[patchi] = t;
        }
    }
    return types;
}

} // namespace Foam

#endif
