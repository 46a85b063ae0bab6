/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::demExchange

Description
    The beads this rank handles in one coupling step, and what goes back to
    LIGGGHTS for them.

    Each rank pulls only the atoms its own LIGGGHTS sub-domain holds
    (position, velocity, radius; the spin only when a model or the spin
    coupling reads it; the last step's velocity only for dv/dt models), in
    tag order. A bead whose centre lies in another rank's cells is handed
    to that rank (handOver), which computes its forces and sends them back
    to the rank whose LIGGGHTS holds it (push). So no rank builds, loops
    over or reduces an array of all beads: the work per rank grows with the
    beads it holds and those that cross its sub-domain's edge.

    The velocity a dv/dt model needs from the last coupling step is kept in
    a LIGGGHTS per-atom property, so it moves with the atom between ranks.

\*---------------------------------------------------------------------------*/

#ifndef demExchange_H
#define demExchange_H

#include <cmath>
#include <vector>

#include "vector.H"
#include "point.H"
#include "label.H"
#include "DynamicList.H"
#include "scalarList.H"
#include "liggghtsBridge.H"

namespace Foam
{

class demExchange
{
public:

    //- One bead as this rank sees it at this coupling step
    struct bead
    {
        label tag;
        point x;
        vector v;
        scalar r;
        vector omega;       //!< zero unless pulled
        vector vPrev;       //!< velocity at the last coupling step
        bool vPrevValid;    //!< vPrev was set (not a new bead, not a resume)
        label origin;       //!< rank whose LIGGGHTS holds the atom
        label atom;         //!< its index there
    };

    //- Scalars per bead in a hand-over record
    static const label beadWidth = 17;

    static void pack(const bead& b, DynamicList<scalar>& out);
    static bead unpack(const scalar* rec);
    //- Every record of a packed list appended to out; how many
    static label unpackAll(const scalarList& records, DynamicList<bead>& out);

private:

    stirtank::LiggghtsBridge& dem_;
    const bool pullsOmega_;
    const bool implicit_;
    const bool pushesTorque_;
    const bool keepsVelocity_;
    label maxTag_;

    //- This rank's own beads (tag order), then those handed to it
    DynamicList<bead> beads_;
    label nOwn_;

    // What is pushed per bead (beads_ order)
    DynamicList<vector> force_;
    DynamicList<scalar> K_;
    DynamicList<vector> uf_;
    DynamicList<vector> torque_;

    //- What goes to LIGGGHTS, in its per-atom layout (3 per vector)
    struct atomArrays
    {
        const bool implicit;
        const bool torqued;
        std::vector<double> drag;
        std::vector<double> K;      //!< empty unless implicit drag
        std::vector<double> uf;     //!< empty unless implicit drag
        std::vector<double> torque; //!< empty unless torques are pushed

        atomArrays(label nAtoms, bool implicit, bool torque);

        //- Atom i's drag, K, uf and torque from a result record r
        void write(label i, const scalar* r);
    };

    //- Bead k's result record (rec[0], the atom, left to the caller)
    void record(label k, scalar* rec) const;
    //- Prefetch the arrays of an own bead a few ahead of k
    void prefetch(const atomArrays& out, label k) const;
    //- Own beads' results into out, handed-over ones into back[origin]
    void sortResults
    (
        const labelList& cells,
        atomArrays& out,
        List<DynamicList<scalar>>& back
    ) const;
    //- This step's velocity into every own atom, for the next dv/dt
    void keepVelocities();

    static bool finiteVector(const vector& w)
    {
        return
            std::isfinite(w.x()) && std::isfinite(w.y()) && std::isfinite(w.z());
    }

public:

    demExchange
    (
        stirtank::LiggghtsBridge& dem,
        bool pullsOmega,
        bool implicitDrag,
        bool pushesTorque,
        bool keepsVelocity
    );

    demExchange(const demExchange&) = delete;
    demExchange& operator=(const demExchange&) = delete;

    //- Pull the beads this rank's LIGGGHTS holds (forgets handed-over ones)
    void pull();

    //- Send own beads send[proc] to rank proc, append the beads sent here;
    //  returns how many came
    label handOver(const UList<DynamicList<label>>& send);

    //- Take a bead of another rank (one placed at a wall here)
    void append(const bead& b);

    //- Forces (and torques) of the beads held here (cells[k] >= 0) to the
    //  LIGGGHTS atoms, on this rank or back to the rank whose atom it is;
    //  the velocity for the next step's dv/dt into every own atom
    void push(const labelList& cells);

    //- Zero what is pushed for every bead seen here, before the forces
    void clearPushed();

    //- Beads this rank sees: own, then handed-over
    label size() const { return beads_.size(); }
    //- The first nOwn() are this rank's LIGGGHTS atoms
    label nOwn() const { return nOwn_; }
    //- Largest tag in LIGGGHTS (all ranks), at the last pull
    label maxTag() const { return maxTag_; }

    const bead& operator[](const label k) const { return beads_[k]; }
    label tag(const label k) const { return beads_[k].tag; }
    const point& x(const label k) const { return beads_[k].x; }
    const vector& v(const label k) const { return beads_[k].v; }
    scalar radius(const label k) const { return beads_[k].r; }
    const vector& omega(const label k) const { return beads_[k].omega; }
    bool finitePosition(const label k) const { return finiteVector(x(k)); }
    bool finiteVelocity(const label k) const { return finiteVector(v(k)); }
    bool finite(const label k) const
    {
        return finitePosition(k) && finiteVelocity(k);
    }

    // What goes back for bead k

        void setForce(const label k, const vector& f) { force_[k] = f; }
        //- LIGGGHTS' implicit drag: coefficient and fluid velocity
        void setImplicitDrag(const label k, const scalar K, const vector& uf)
        {
            K_[k] = K;
            uf_[k] = uf;
        }
        void setTorque(const label k, const vector& T) { torque_[k] = T; }
};

} // namespace Foam

#endif
