/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "demExchange.H"
#include "rankExchange.H"
#include "couplingTools.H"

#include <algorithm>
#include <vector>

namespace
{

//- The LIGGGHTS property that carries the last step's velocity (and 1 once set)
const char* const velocityProperty = "stirtankVPrev";

//- Scalars per result sent back: atom, force 3, K, uf 3, torque 3
const Foam::label resultWidth = 11;

//- The atoms' indices in ascending tag order: a radix sort (two passes of
//  16 bits), O(n) where a comparison sort of the thesis charge took 6 ms
std::vector<int> tagOrder(const int* tags, const Foam::label n)
{
    std::vector<int> order(n);
    std::vector<int> scratch(n);
    for (Foam::label i = 0; i < n; ++i)
    {
        order[i] = int(i);
    }
    std::vector<int> count(1 << 16);
    for (const int shift : {0, 16})
    {
        std::fill(count.begin(), count.end(), 0);
        for (Foam::label i = 0; i < n; ++i)
        {
            ++count[(unsigned(tags[i]) >> shift) & 0xFFFF];
        }
        int start = 0;
        for (int& c : count)
        {
            const int m = c;
            c = start;
            start += m;
        }
        for (Foam::label k = 0; k < n; ++k)
        {
            const int i = order[k];
            scratch[count[(unsigned(tags[i]) >> shift) & 0xFFFF]++] = i;
        }
        order.swap(scratch);
    }
    return order;
}

} // namespace


void Foam::demExchange::pack(const bead& b, DynamicList<scalar>& out)
{
    out.append(scalar(b.tag));
    for (direction d = 0; d < 3; ++d) out.append(b.x[d]);
    for (direction d = 0; d < 3; ++d) out.append(b.v[d]);
    out.append(b.r);
    for (direction d = 0; d < 3; ++d) out.append(b.omega[d]);
    for (direction d = 0; d < 3; ++d) out.append(b.vPrev[d]);
    out.append(b.vPrevValid ? 1 : 0);
    out.append(scalar(b.origin));
    out.append(scalar(b.atom));
}


Foam::demExchange::bead Foam::demExchange::unpack(const scalar* rec)
{
    bead b;
    b.tag = label(rec[0]);
    b.x = point(rec[1], rec[2], rec[3]);
    b.v = vector(rec[4], rec[5], rec[6]);
    b.r = rec[7];
    b.omega = vector(rec[8], rec[9], rec[10]);
    b.vPrev = vector(rec[11], rec[12], rec[13]);
    b.vPrevValid = rec[14] > 0.5;
    b.origin = label(rec[15]);
    b.atom = label(rec[16]);
    return b;
}


Foam::demExchange::demExchange
(
    stirtank::LiggghtsBridge& dem,
    const bool pullsOmega,
    const bool implicitDrag,
    const bool pushesTorque,
    const bool keepsVelocity
)
:
    dem_(dem),
    pullsOmega_(pullsOmega),
    implicit_(implicitDrag),
    pushesTorque_(pushesTorque),
    keepsVelocity_(keepsVelocity),
    maxTag_(0),
    beads_(),
    nOwn_(0)
{
    if (keepsVelocity_)
    {
        // vx vy vz, and 1 once set (a new atom, or any after a restart: 0)
        dem_.defineAtomProperty(velocityProperty, 4);
    }
}


void Foam::demExchange::pull()
{
    maxTag_ = dem_.maxTag();
    const label n = dem_.nLocal();
    const int* tags = dem_.tags();
    double* const* x = dem_.x();
    double* const* v = dem_.v();
    const double* r = dem_.radius();
    double* const* w = pullsOmega_ ? dem_.omega() : nullptr;
    double* const* vp =
        keepsVelocity_ ? dem_.atomProperty(velocityProperty) : nullptr;

    // Tag order, whatever order LIGGGHTS keeps its atoms in (it sorts and
    // migrates them): every sum over beads is then the same in a resumed run
    const std::vector<int> order(tagOrder(tags, n));

    const label me = Pstream::myProcNo();
    beads_.setSize(n);
    for (label k = 0; k < n; ++k)
    {
        // LIGGGHTS keeps its atoms sorted in space, not by tag: ask for the
        // atom a few tags on (couplingTools.H's prefetch, a hint only)
        if (k + prefetchAhead < n)
        {
            const label a = order[k + prefetchAhead];
            __builtin_prefetch(x[a]);
            __builtin_prefetch(v[a]);
            __builtin_prefetch(r + a);
            if (w)
            {
                __builtin_prefetch(w[a]);
            }
            if (vp)
            {
                __builtin_prefetch(vp[a]);
            }
        }
        const label i = order[k];
        bead& b = beads_[k];
        b.tag = tags[i];
        b.x = point(x[i][0], x[i][1], x[i][2]);
        b.v = vector(v[i][0], v[i][1], v[i][2]);
        b.r = r[i];
        b.omega = w ? vector(w[i][0], w[i][1], w[i][2]) : vector::zero;
        b.vPrev = vp ? vector(vp[i][0], vp[i][1], vp[i][2]) : vector::zero;
        b.vPrevValid = vp && vp[i][3] > 0.5;
        b.origin = me;
        b.atom = i;
    }
    nOwn_ = n;
}


Foam::label Foam::demExchange::handOver(const UList<DynamicList<label>>& send)
{
    List<DynamicList<scalar>> records(Pstream::nProcs());
    forAll(send, proci)
    {
        if (proci == Pstream::myProcNo())
        {
            continue;
        }
        records[proci].reserve(beadWidth*send[proci].size());
        for (const label k : send[proci])
        {
            pack(beads_[k], records[proci]);
        }
    }
    const List<scalarList> recv(exchangeRecords(records));
    label n = 0;
    forAll(recv, proci)
    {
        if (proci == Pstream::myProcNo())
        {
            continue;
        }
        n += unpackAll(recv[proci], beads_);
    }
    return n;
}


Foam::label Foam::demExchange::unpackAll
(
    const scalarList& records,
    DynamicList<bead>& out
)
{
    label n = 0;
    for (label j = 0; j + beadWidth <= records.size(); j += beadWidth)
    {
        out.append(unpack(&records[j]));
        ++n;
    }
    return n;
}


void Foam::demExchange::append(const bead& b)
{
    beads_.append(b);
}


void Foam::demExchange::clearPushed()
{
    const label n = beads_.size();
    force_.setSize(n);
    force_ = Zero;
    K_.setSize(implicit_ ? n : 0);
    K_ = Zero;
    uf_.setSize(implicit_ ? n : 0);
    uf_ = Zero;
    torque_.setSize(pushesTorque_ ? n : 0);
    torque_ = Zero;
}


Foam::demExchange::atomArrays::atomArrays
(
    const label nAtoms,
    const bool implicit,
    const bool torque
)
:
    implicit(implicit),
    torqued(torque),
    drag(3*nAtoms, 0.0),
    K(implicit ? nAtoms : 0, 0.0),
    uf(implicit ? 3*nAtoms : 0, 0.0),
    torque(torque ? 3*nAtoms : 0, 0.0)
{}


void Foam::demExchange::atomArrays::write(const label i, const scalar* r)
{
    for (direction d = 0; d < 3; ++d)
    {
        drag[3*i + d] = r[d];
        if (implicit)
        {
            uf[3*i + d] = r[4 + d];
        }
        if (torqued)
        {
            torque[3*i + d] = r[7 + d];
        }
    }
    if (implicit)
    {
        K[i] = r[3];
    }
}


void Foam::demExchange::record(const label k, scalar* rec) const
{
    for (direction d = 0; d < 3; ++d)
    {
        rec[1 + d] = force_[k][d];
        rec[5 + d] = implicit_ ? uf_[k][d] : 0;
        rec[8 + d] = pushesTorque_ ? torque_[k][d] : 0;
    }
    rec[4] = implicit_ ? K_[k] : 0;
}


void Foam::demExchange::prefetch(const atomArrays& out, const label k) const
{
    if (k + prefetchAhead < nOwn_)
    {
        const label a = beads_[k + prefetchAhead].atom;
        __builtin_prefetch(out.drag.data() + 3*a, 1);
        if (implicit_)
        {
            __builtin_prefetch(out.K.data() + a, 1);
            __builtin_prefetch(out.uf.data() + 3*a, 1);
        }
    }
}


void Foam::demExchange::sortResults
(
    const labelList& cells,
    atomArrays& out,
    List<DynamicList<scalar>>& back
) const
{
    scalar rec[resultWidth];
    forAll(beads_, k)
    {
        prefetch(out, k);
        if (k >= cells.size() || cells[k] < 0 || k >= force_.size())
        {
            continue;
        }
        const bead& b = beads_[k];
        record(k, rec);
        if (k < nOwn_)
        {
            out.write(b.atom, rec + 1);
        }
        else
        {
            rec[0] = scalar(b.atom);
            for (label j = 0; j < resultWidth; ++j)
            {
                back[b.origin].append(rec[j]);
            }
        }
    }
}


void Foam::demExchange::keepVelocities()
{
    double* const* vp = dem_.atomProperty(velocityProperty);
    for (label k = 0; k < nOwn_; ++k)
    {
        if (k + prefetchAhead < nOwn_)
        {
            __builtin_prefetch(vp[beads_[k + prefetchAhead].atom], 1);
        }
        const bead& b = beads_[k];
        for (direction d = 0; d < 3; ++d)
        {
            vp[b.atom][d] = b.v[d];
        }
        vp[b.atom][3] = finiteVelocity(k) ? 1 : 0;
    }
}


void Foam::demExchange::push(const labelList& cells)
{
    const label nAtoms = dem_.nLocal();
    if (nAtoms != nOwn_)
    {
        FatalErrorInFunction
            << "LIGGGHTS holds " << nAtoms << " atoms here, " << nOwn_
            << " were pulled: no DEM step may run between pull and push"
            << exit(FatalError);
    }
    atomArrays out(nAtoms, implicit_, pushesTorque_);
    List<DynamicList<scalar>> back(Pstream::nProcs());
    sortResults(cells, out, back);
    const List<scalarList> recv(exchangeRecords(back));
    forAll(recv, proci)
    {
        if (proci == Pstream::myProcNo())
        {
            continue;
        }
        const scalarList& r = recv[proci];
        for (label j = 0; j + resultWidth <= r.size(); j += resultWidth)
        {
            out.write(label(r[j]), &r[j + 1]);
        }
    }
    dem_.pushLocalFluidForce
    (
        out.drag.data(),
        implicit_ ? out.K.data() : nullptr,
        implicit_ ? out.uf.data() : nullptr
    );
    if (pushesTorque_)
    {
        dem_.pushLocalTorque(out.torque.data());
    }
    if (keepsVelocity_)
    {
        keepVelocities();
    }
}
