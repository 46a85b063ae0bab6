/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::momentumExchange

Description
    The forces between fluid and beads for one coupling step: the drag
    (implicit coefficient K, run-time selected law) and the extra forces
    (explicit, each a run-time selected model, exactly those named in
    forceModels), and, with spinCoupling, the rotational drag torque
    pi muF dp^3 (0.5 curl U - omega) (Stokes; thesis section 5.2.2).

    Each bead's force goes to the exchange arrays for LIGGGHTS; the fluid
    gets the cell fields Ksl, Ksl Us and the explicit reaction (kinematic,
    divided by rhoF), and solves with -Ksl U implicit, so dense or fine cases
    stay stable.

    Momentum bookkeeping: at the fluid velocity the beads saw, the sum over
    beads of every force whose reaction the VANS form gives the fluid (drag
    and the reacting models) and the sum over cells of the fluid's source,
    rhoF V (KslUs - Ksl U + fReaction), cancel to round-off (without
    smoothing, which spreads Ksl and KslUs separately). The fluid then
    solves with Ksl U implicit, so over a step it takes -K (U_new - v)
    against the beads' K (U_old - v): a difference of order K dU, the price
    of the implicit drag's stability, logged as sumFluidSolved.

    turbulentDrag (optional, run-time selected) multiplies K by the factor
    the liquid's turbulence gives the drag, from the dissipation rate in the
    bead's cell: the turbulence model's epsilon, or, in a laminar case, an
    epsilon field read once from the start time and held fixed (a prescribed
    dissipation, for verification).

    With an implicit virtual mass (addedMassCoupling) the beads move with
    their added mass and the fluid takes its local dU/dt on the diagonal,
    in Ksl (with Ksl U_old in KslUs, so its source at the velocity the beads
    saw holds no added-mass term).

    forceLog N writes postProcessing/particleForces.dat: per step, for
    atom ids 1..N, what the bead saw and each model's force.

\*---------------------------------------------------------------------------*/

#ifndef momentumExchange_H
#define momentumExchange_H

#include "volFields.H"
#include "addedMassCoupling.H"
#include "couplingFields.H"
#include "couplingLog.H"
#include "dissipationRate.H"
#include "demExchange.H"
#include "dragModel.H"
#include "fieldSmoother.H"
#include "forceModel.H"
#include "particleSample.H"
#include "turbulentDragCorrection.H"
#include "vansForm.H"

namespace Foam
{

class momentumExchange
{
    const fvMesh& mesh_;
    const vansForm form_;
    const scalar rhoF_;
    const scalar muF_;
    //- LIGGGHTS integrates the drag implicitly (it gets K and uf)
    const bool implicitParticles_;
    //- dragVelocity flux: beads see the velocity rebuilt from the face
    //  fluxes and the fluid a deferred correction to match (sharp eps jumps
    //  on hex meshes, e.g. a bed surface); cell (default): the cell U, the
    //  robust choice on tetrahedral meshes
    const bool fluxVelocity_;
    //- Rotational drag torque on the beads (LIGGGHTS transfer_torque)
    const bool spinCoupling_;
    //- Atom ids 1..forceLog_ go to particleForces.dat (0: none)
    const label forceLog_;
    const fieldSmoother& smoother_;

    couplingFields fields_;
    autoPtr<dragModel> drag_;
    autoPtr<turbulentDragCorrection> turbulentDrag_;
    //- The turbulence model's epsilon, or one read at the start and held
    dissipationRate dissipation_;
    //- This step's dissipation rate (null: no turbulent drag correction)
    const volScalarField* epsilon_;
    PtrList<forceModel> forces_;
    List<bool> reacts_;
    //- Implicit added mass (a model with implicitAddedMass): null if none
    autoPtr<addedMassCoupling> addedMass_;
    bool needsOmega_;
    bool needsAcceleration_;

    volScalarField Ksl_;
    volVectorField KslUs_;
    volVectorField fReaction_;

    //- The entry in demExchange of each held sample (heldSamples' order)
    DynamicList<label> heldEntries_;

    vector sumForce_;
    vector sumReacting_;
    vector sumFluidSource_;

    autoPtr<particleForceLog> forceLogFile_;

    //- The beads this rank holds, as the models see them (their entries
    //  in beads to heldEntries_)
    DynamicList<particleSample> heldSamples
    (
        const demExchange& beads,
        const labelList& cells,
        const volScalarField& voidfraction,
        const volVectorField& U
    );

    //- The drag coefficient K of a bead [kg/s], with the turbulent correction
    scalar dragK(const particleSample& s) const;

    //- Rotational drag torque on a bead (spin coupling)
    vector spinTorque(const particleSample& s) const;

    //- The fluid's source, -Ksl U + KslUs + fReaction, at U [N]
    vector fluidSource(const vectorField& U) const;

    void logParticleForces(const UList<particleSample>& held) const;

public:

    momentumExchange
    (
        const dictionary& dict,
        vansForm form,
        const fieldSmoother& smoother,
        const volVectorField& U,
        const surfaceScalarField& phi,
        const volScalarField& p,
        const volScalarField& voidfraction,
        const MRFZoneList& MRF,
        const vector& g,
        scalar rhoF,
        scalar muF
    );

    //- Forces of this step for the beads in cells: into beads' push arrays
    //  and the fluid's exchange fields (also with no bead: the fields go to
    //  zero and the models drop the state of beads that have left)
    void compute
    (
        demExchange& beads,
        const labelList& cells,
        const volScalarField& voidfraction
    );

    //- Write the models' per-bead state (Basset history) for a restart
    void writeState(const fileName& dir) const;

    //- Does LIGGGHTS have to hand over the spin?
    bool needsOmega() const { return needsOmega_; }
    //- ... and the last coupling step's velocity (dv/dt models)?
    bool needsAcceleration() const { return needsAcceleration_; }
    bool implicitParticles() const { return implicitParticles_; }
    bool spinCoupling() const { return spinCoupling_; }

    // Exchange fields for the fluid, kinematic (divided by rhoF)
    const volScalarField& Ksl() const { return Ksl_; }
    const volVectorField& KslUs() const { return KslUs_; }
    const volVectorField& fReaction() const { return fReaction_; }

    //- Sum over beads of the fluid's force on them [N]
    const vector& sumForce() const { return sumForce_; }
    //- ... of the part whose reaction the fluid takes [N]
    const vector& sumReacting() const { return sumReacting_; }
    //- The fluid's source at the velocity the beads saw [N]
    const vector& sumFluidSource() const { return sumFluidSource_; }
    //- The fluid's source at its solved velocity [N]
    vector sumFluidSolved() const;
};

} // namespace Foam

#endif
