/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "particleCells.H"
#include "rankExchange.H"
#include "Pstream.H"
#include "HashSet.H"

#include <algorithm>

Foam::particleCells::particleCells(const particleLocator& locator)
:
    locator_(locator),
    cells_(),
    lastTags_(),
    lastCells_(),
    nParticles_(0),
    nLost_(0),
    nNonFinite_(0)
{}


Foam::label Foam::particleCells::lastCell(const label tag) const
{
    const label* end = lastTags_.cdata() + lastTags_.size();
    const label* it = std::lower_bound(lastTags_.cdata(), end, tag);
    return it != end && *it == tag ? lastCells_[it - lastTags_.cdata()] : -1;
}


Foam::label Foam::particleCells::find(const point& x, const label last) const
{
    const label c = locator_.findNear(x, last);
    // findNear gives up on a point beyond a wall face of the last cell: a
    // bead at a blade tip (2.5 m/s, a blade cell per step) can be past the
    // thin blade in a fluid cell on its other side, so search in full
    if (c < 0 && last >= 0)
    {
        return locator_.find(x, last);
    }
    return c;
}


void Foam::particleCells::locate(demExchange& beads)
{
    const label nOwn = beads.nOwn();
    const label me = Pstream::myProcNo();
    cells_.setSize(nOwn);
    nNonFinite_ = 0;
    List<DynamicList<label>> send(Pstream::nProcs());
    DynamicList<label> unclaimed;
    DynamicList<label> ranks;
    // own beads come in tag order: walk the last step's tags alongside
    label j = 0;
    for (label k = 0; k < nOwn; ++k)
    {
        cells_[k] = -1;
        const label tag = beads.tag(k);
        while (j < lastTags_.size() && lastTags_[j] < tag)
        {
            ++j;
        }
        const label last =
            j < lastTags_.size() && lastTags_[j] == tag ? lastCells_[j] : -1;
        if (!beads.finite(k))
        {
            ++nNonFinite_;
            continue;
        }
        cells_[k] = find(beads.x(k), last);
        if (cells_[k] >= 0)
        {
            continue;
        }
        locator_.ranksHolding(beads.x(k), ranks);
        for (const label proci : ranks)
        {
            send[proci].append(k);
        }
        if (ranks.empty())
        {
            unclaimed.append(k);
        }
    }
    nParticles_ = returnReduce(nOwn, sumOp<label>());
    reduce(nNonFinite_, sumOp<label>());

    if (Pstream::parRun())
    {
        beads.handOver(send);
        // The beads sent here: those in this rank's cells are held here, and
        // their ranks are told so (by atom index)
        cells_.setSize(beads.size(), -1);
        List<DynamicList<scalar>> taken(Pstream::nProcs());
        for (label k = nOwn; k < beads.size(); ++k)
        {
            cells_[k] = find(beads.x(k), lastCell(beads.tag(k)));
            if (cells_[k] >= 0)
            {
                taken[beads[k].origin].append(scalar(beads[k].atom));
            }
        }
        const List<scalarList> takenHere(exchangeRecords(taken));
        labelHashSet held;
        forAll(takenHere, proci)
        {
            if (proci != me)
            {
                for (const scalar a : takenHere[proci])
                {
                    held.insert(label(a));
                }
            }
        }
        forAll(send, proci)
        {
            for (const label k : send[proci])
            {
                if (!held.found(beads[k].atom))
                {
                    unclaimed.append(k);
                    held.insert(beads[k].atom);  // once, if sent to several
                }
            }
        }
    }

    const label nUnclaimed = returnReduce(unclaimed.size(), sumOp<label>());
    nLost_ = nUnclaimed > 0 ? nUnclaimed - placeAtWalls(beads, unclaimed) : 0;

    // Held beads by tag, for the next step
    DynamicList<label> order;
    forAll(cells_, k)
    {
        if (cells_[k] >= 0)
        {
            order.append(k);
        }
    }
    // own beads come sorted; those handed here are few: sort them, merge
    const auto byTag =
        [&](const label a, const label b) { return beads.tag(a) < beads.tag(b); };
    label* ownEnd = std::upper_bound(order.begin(), order.end(), nOwn - 1);
    std::sort(ownEnd, order.end(), byTag);
    std::inplace_merge(order.begin(), ownEnd, order.end(), byTag);
    lastTags_.setSize(order.size());
    lastCells_.setSize(order.size());
    forAll(order, i)
    {
        lastTags_[i] = beads.tag(order[i]);
        lastCells_[i] = cells_[order[i]];
    }
}


Foam::label Foam::particleCells::placeAtWalls
(
    demExchange& beads,
    const labelList& unclaimed
)
{
    // Every rank sees the unclaimed beads of all (few); of the ranks whose
    // wall is within reach the nearest takes each (ties: the lowest rank)
    List<scalarList> all(Pstream::nProcs());
    {
        DynamicList<scalar> mine(demExchange::beadWidth*unclaimed.size());
        for (const label k : unclaimed)
        {
            demExchange::pack(beads[k], mine);
        }
        all[Pstream::myProcNo()].transfer(mine);
    }
    Pstream::gatherList(all);
    Pstream::scatterList(all);
    DynamicList<demExchange::bead> u;
    for (const scalarList& rec : all)
    {
        demExchange::unpackAll(rec, u);
    }
    const label n = u.size();
    labelList cell(n, -1);
    scalarList nearest(n, GREAT);
    forAll(u, j)
    {
        cell[j] = locator_.findNearWall(u[j].x, u[j].r, nearest[j]);
    }
    scalarList nearestAll(nearest);
    Pstream::listCombineGather(nearestAll, minEqOp<scalar>());
    Pstream::listCombineScatter(nearestAll);
    labelList rank(n, Pstream::nProcs());
    forAll(u, j)
    {
        if (cell[j] >= 0 && nearest[j] == nearestAll[j])
        {
            rank[j] = Pstream::myProcNo();
        }
    }
    Pstream::listCombineGather(rank, minEqOp<label>());
    Pstream::listCombineScatter(rank);

    // Own beads are found by atom index among this rank's unclaimed
    Map<label> ownEntry;
    for (const label k : unclaimed)
    {
        ownEntry.set(beads[k].atom, k);
    }
    label placed = 0;
    label named = 0;
    forAll(u, j)
    {
        if (rank[j] == Pstream::nProcs())
        {
            if (named < 5)
            {
                const demExchange::bead& b = u[j];
                Info<< "    lost particle tag " << b.tag << " at (" << b.x.x()
                    << ' ' << b.x.y() << ' ' << b.x.z() << "), velocity ("
                    << b.v.x() << ' ' << b.v.y() << ' ' << b.v.z() << ")"
                    << endl;
                ++named;
            }
            continue;
        }
        ++placed;
        if (rank[j] != Pstream::myProcNo())
        {
            continue;
        }
        if (u[j].origin == Pstream::myProcNo())
        {
            cells_[ownEntry[u[j].atom]] = cell[j];
        }
        else
        {
            beads.append(u[j]);
            cells_.append(cell[j]);
        }
    }
    return placed;
}
