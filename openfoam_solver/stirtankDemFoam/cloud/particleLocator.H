/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::particleLocator

Description
    Finds the local cell holding a point, fast for particles that moved
    little: the last known cell is tried first, then a walk from it, then
    the octree. Points outside this rank's bounding box are rejected
    without a search (every rank sees every particle).

\*---------------------------------------------------------------------------*/

#ifndef particleLocator_H
#define particleLocator_H

#include "fvMesh.H"
#include "meshSearch.H"
#include "boundBox.H"

namespace Foam
{

class particleLocator
{
    const fvMesh& mesh_;
    meshSearch search_;
    boundBox bounds_;

public:

    explicit particleLocator(const fvMesh& mesh)
    :
        mesh_(mesh),
        search_(mesh),
        bounds_(mesh.points(), false)
    {
        // A little slack so points on the boundary are not rejected
        bounds_.inflate(1e-6);
    }

    //- Local cell holding p, or -1; seed is a cell that may hold it
    label find(const point& p, const label seed) const
    {
        if (!bounds_.contains(p))
        {
            return -1;
        }
        if (seed >= 0 && mesh_.pointInCell(p, seed, polyMesh::FACE_PLANES))
        {
            return seed;
        }
        return search_.findCell(p, seed, true);
    }
};

} // namespace Foam

#endif
