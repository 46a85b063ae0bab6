/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Description
    Small facts the coupling uses in several places: a sphere's volume, the
    patch types of particle-derived fields (zero gradient, so smoothing
    keeps the volume integral, except where the mesh imposes a constraint:
    cyclic, processor, empty, symmetry...), and prefetch hints for the bead
    loops.

    Why prefetch: the beads come in tag order and the cells they sit in are
    numbered otherwise, so every per-cell read in a bead loop is a cache
    miss that the loop waits for. Asking for bead k + prefetchAhead's cell
    data while bead k is worked on hides that wait. A hint only: no value
    read or computed depends on it.

\*---------------------------------------------------------------------------*/

#ifndef couplingTools_H
#define couplingTools_H

#include "fvMesh.H"
#include "mathematicalConstants.H"

#include <cstdint>

namespace Foam
{

//- How many beads ahead a bead loop asks for per-cell data
constexpr label prefetchAhead = 8;

//- Ask for the cache lines of [begin, end) (a hint, see above)
inline void prefetchRange(const void* begin, const void* end)
{
    const std::uintptr_t line = 64;
    std::uintptr_t a = reinterpret_cast<std::uintptr_t>(begin) & ~(line - 1);
    const std::uintptr_t e = reinterpret_cast<std::uintptr_t>(end);
    for (; a < e; a += line)
    {
        __builtin_prefetch(reinterpret_cast<const void*>(a));
    }
}

//- Ask for one cell's entry of a field (a hint; a negative cell: nothing)
template<class Type>
inline void prefetchCell(const UList<Type>& field, const label celli)
{
    if (celli >= 0)
    {
        __builtin_prefetch(field.cdata() + celli);
    }
}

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
