/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::addedMassCoupling

Description
    Implicit added mass (virtualMass with implicit true). A bead of mass m
    with added mass m_a obeys

        (m + m_a) dv/dt = K (U - v) + F + m_a DU/Dt + m g + C,

    F the other fluid forces, C the contacts. LIGGGHTS integrates
    m dv/dt = K'(U - v) + F' + m g + C, so with s = m/(m + m_a) the exchange
    pushes

        K' = s K,   F' = s (F + m_a DU/Dt) - (1 - s) R,

    where R = m g + C is the non-fluid force of the last two coupling steps,
    averaged: each step's is m dv/dt there less the mean fluid force the DEM
    applied (K'(U - v_mean) + F', v_mean from the displacement for the
    implicit particle drag); a bead seen for the first time (or one that
    jumped across a periodic boundary) gets R = m g. At rest or at its
    terminal velocity the force is the explicit form's; only the contacts'
    share of the added mass lags, by a step and a half.

    Why two steps: a bead resting on the floor has a Hertz period near the
    coupling step (1.1 ms for 2 mm glass at 10 MPa), and with R from the
    last step alone a landing could end in a hop that never decays, in
    contact one step and off the floor the next, R alternating between
    m g + 2C and m g and driving it (seen in 3 of 9 added-mass coefficients
    0.45-0.6 of the settling scene); the mean of two steps holds no
    alternating part, and every one of 16 came to rest.

    The fluid takes the opposite of what the beads get, less the forces
    whose reaction it already carries (model A's pressure-gradient force,
    F - FReaction, whole: a bead resting on the floor then gives the liquid
    nothing), with the added mass's local dU/dt implicit:
    -s m_a (U_new - U_old)/dt on its diagonal. Why: the explicit form lags dv/dt and dU/dt by one step, and
    in a dense cell with a stiff drag (a turbulent drag correction) the
    lagged terms amplify an alternating mode; a one-cell linear analysis of
    this sequence is stable for every void fraction and drag time with both
    sides implicit, unstable in dense cells with either side explicit.

    State per tag (for R): position, K', U, F' and R of the last step; the
    velocity change comes from the sample's dv/dt (momentumExchange keeps
    the previous velocities for every dv/dt model).

\*---------------------------------------------------------------------------*/

#ifndef addedMassCoupling_H
#define addedMassCoupling_H

#include "particleSample.H"
#include "List.H"
#include "boolList.H"
#include "DynamicList.H"
#include "dictionary.H"

namespace Foam
{

class addedMassCoupling
{
    const scalar rhoP_;
    const vector g_;
    //- LIGGGHTS integrates the drag implicitly (v_mean from displacement)
    const bool implicitParticles_;

    List<point> xPrev_;
    List<scalar> KPrev_;
    List<vector> UfPrev_;
    List<vector> FPrev_;
    //- The rest force estimated at the last step (R averages it with now's)
    List<vector> RPrev_;
    boolList valid_;
    //- Held by this rank in this step
    //- Held here in this step (all false between steps)
    boolList seen_;
    //- The tags (- 1) held here in this step and in the last: only those
    //  are touched, so a step costs what this rank holds
    DynamicList<label> seenNow_;
    DynamicList<label> seenBefore_;

public:

    //- What one bead gets, and the fluid's implicit coefficient
    struct split
    {
        scalar K;           //!< drag coefficient to push [kg/s]
        vector F;           //!< explicit force to push [N]
        vector FReacting;   //!< its part whose reaction the fluid takes [N]
        vector FReaction;   //!< of that, what the fluid takes explicitly [N]
        scalar Kfluid;      //!< s m_a/dt on the fluid's diagonal [kg/s]
    };

    addedMassCoupling
    (
        const dictionary& dict,
        const vector& g,
        bool implicitParticles
    );

    //- Start a step: size the per-tag state to the largest tag (new tags
    //  start unknown), nothing seen yet
    void beginStep(label maxTag);

    //- End a step: forget the tags this rank did not hold (a bead that
    //  comes back later must not meet a stale state)
    void endStep();

    //- The implicit form for bead s, given its drag K, explicit force F (with
    //  the added mass's m_a DU/Dt), the part FReaction the fluid reacts to,
    //  the added mass m_a and the fluid's dU/dt in its cell; records the
    //  state for the next step
    split apply
    (
        const particleSample& s,
        scalar K,
        const vector& F,
        const vector& FReaction,
        scalar ma,
        const vector& ddtU,
        scalar dt
    );

    //- The rest force R = m g + C of the last step, estimated [N]
    vector restForce(const particleSample& s, scalar m, scalar dt) const;
};

} // namespace Foam

#endif
