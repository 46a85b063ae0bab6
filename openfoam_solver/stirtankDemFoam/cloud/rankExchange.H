/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Description
    Sparse exchange of flat records between ranks: each rank sends every
    other rank the list it has for it (often none) and gets back what each
    rank sent it. Only non-empty lists travel; the sizes themselves are one
    all-to-all of a count per rank pair (PstreamBuffers), so the cost of a
    step's hand-over grows with the beads that cross, not with all beads.

\*---------------------------------------------------------------------------*/

#ifndef rankExchange_H
#define rankExchange_H

#include "DynamicList.H"
#include "PstreamBuffers.H"
#include "UIPstream.H"
#include "UOPstream.H"
#include "scalarList.H"

namespace Foam
{

//- send[proc]: the records for proc; returns, per proc, what it sent here
//  (this rank's own list is passed through)
inline List<scalarList> exchangeRecords(const UList<DynamicList<scalar>>& send)
{
    const label me = Pstream::myProcNo();
    List<scalarList> recv(Pstream::nProcs());
    recv[me] = send[me];
    if (!Pstream::parRun())
    {
        return recv;
    }
    PstreamBuffers buffers(Pstream::commsTypes::nonBlocking);
    forAll(send, proci)
    {
        if (proci != me && send[proci].size())
        {
            UOPstream os(proci, buffers);
            os << send[proci];
        }
    }
    labelList sizes;
    buffers.finishedSends(sizes);
    forAll(sizes, proci)
    {
        if (proci != me && sizes[proci] > 0)
        {
            UIPstream is(proci, buffers);
            is >> recv[proci];
        }
    }
    return recv;
}

} // namespace Foam

#endif
